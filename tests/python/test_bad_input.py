# Bad arguments raise ValueError with one line that starts with the argument's name.
import numpy as np
import pytest

import poresph

PORE = np.ones((6, 6, 8), dtype=bool)


@pytest.mark.parametrize("call, name", [
    (lambda: poresph.tortuosity(np.ones(8, dtype=bool), dx=1e-4), "image"),
    (lambda: poresph.tortuosity(np.ones((2, 3, 4, 5), dtype=bool), dx=1e-4), "image"),
    (lambda: poresph.tortuosity(np.zeros((6, 6, 8), dtype=bool), dx=1e-4), "image"),
    (lambda: poresph.tortuosity(np.ones((6, 6), dtype=complex), dx=1e-4, pore_value=1), "image"),
    (lambda: poresph.tortuosity(np.full((6, 6, 8), np.nan), dx=1e-4, threshold=0.5, pore_below=True), "image"),
    (lambda: poresph.tortuosity(np.ones((6, 6, 8), dtype=np.uint8), dx=1e-4), "pore_value"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, pore_value=1, threshold=0.5), "pore_value and threshold"),
    (lambda: poresph.tortuosity(PORE.astype(float), dx=1e-4, threshold=0.5), "threshold"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, pore_below=True), "pore_below/pore_above"),
    (lambda: poresph.tortuosity(PORE), "dx"),
    (lambda: poresph.tortuosity(PORE, dx=0.0), "dx"),
    (lambda: poresph.tortuosity(PORE, dx=float("nan")), "dx"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, method="fast"), "method"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, method="tensor"), "method"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, axis=3), "axis"),
    (lambda: poresph.tortuosity(PORE[:, :, 0], dx=1e-4, axis="z"), "axis"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, periodic="some"), "periodic"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, lateral="open"), "lateral"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, integrator="rk4", method="transient"), "integrator"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, tv=[0.1]), "tv"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, threads=-1), "threads"),
    (lambda: poresph.plates(size=[2e-3, 2e-3, 2e-3], dx=0.2e-3, plate_length=(3e-3, 2e-3)), "plate_length"),
    (lambda: poresph.plates(size=[2e-3, 2e-3], dx=0.2e-3), "size"),
    (lambda: poresph.plates(size=[2e-3, 2e-3, 2e-3], dx=0.2e-3, porosity=1.5), "porosity"),
    (lambda: poresph.spheres(periodic="all"), "periodic"),
    (lambda: poresph.inline(dim=4), "dim"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, crop="0:4"), "crop"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, crop=[(0, 4), "y"]), "crop"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, crop=((0, 4), (0, 4))), "crop"),  # 2 ranges for a 3-D image
    (lambda: poresph.tortuosity(PORE, dx=1e-4, coarsen=0), "coarsen"),
    (lambda: poresph.tortuosity(PORE, dx=1e-4, raw_dims=(6, 6, 8)), "raw_dims"),
    (lambda: poresph.medium_from_image("sample.png", dx=1e-4), "image"),
])
def test_bad_argument_raises_value_error_naming_it(call, name):
    with pytest.raises(ValueError) as e:
        call()
    message = str(e.value)
    assert message.startswith(name + ":"), message
    assert "\n" not in message
