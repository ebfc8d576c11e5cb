# read_medium / write_medium and the generators: round trips, seeds, analytic porosities.
import math
import os
import threading

import numpy as np
import pytest

import poresph
from conftest import particles, porous_labels


def small_plates(seed):
    return poresph.plates(size=[4e-3, 4e-3, 4e-3], dx=0.2e-3, porosity=0.7, seed=seed,
                          plate_thickness=(0.4e-3, 0.6e-3))


def test_write_then_read_gives_the_same_medium(tmp_path):
    m = poresph.medium_from_image(porous_labels((10, 9, 12), seed=1), 1e-4, pore_value=0)
    path = str(tmp_path / "m.vdb")
    poresph.write_medium(path, m)
    back = poresph.read_medium(path)
    assert back.source == path
    ours, theirs = particles(m), particles(back)
    for field in ours:  # positions are stored as float offsets within their voxel: rounding only
        assert np.allclose(ours[field], theirs[field], rtol=0, atol=1e-15), field
    assert np.array_equal(ours["kind"], theirs["kind"])
    assert np.array_equal(m.solid, back.solid)
    assert back.info == m.info
    assert (back.dim, back.axis, back.dx, back.lo, back.hi) == (m.dim, m.axis, m.dx, m.lo, m.hi)
    assert os.listdir(tmp_path) == ["m.vdb"]  # written through a temporary, renamed


def test_arrays_are_read_only_views_with_the_documented_shapes():
    m = poresph.medium_from_image(np.ones((6, 5, 7), dtype=bool), 1e-4)
    n = len(m)
    assert m.positions.shape == (n, 3) and m.kind.shape == (n,) and m.kind.dtype == np.int32
    assert m.solid.shape == (6, 5, 7) and m.pore.dtype == bool and m.pore.all()
    assert not m.positions.flags.writeable
    assert m.positions.base is not None  # a view of the medium's memory, not a copy
    fluid = m.kind == 0
    assert fluid.sum() == 6 * 5 * 7 and (m.kind == 1).sum() == 3 * 6 * 5  # three inlet layers
    assert m.volume[fluid] == pytest.approx(1e-12)


def test_reading_from_threads_after_solver_threads_never_hangs(tmp_path):
    # readMedium parses in a forked child; the host here is a Python process that has run OpenMP
    # and TBB (the write), with reads forking from three threads at once (the GIL is released).
    path = str(tmp_path / "m.vdb")
    poresph.write_medium(path, poresph.medium_from_image(np.ones((8, 8, 8), dtype=bool), 1e-4))
    poresph.tortuosity(np.ones((8, 8, 10), dtype=bool), dx=1e-4, threads=2)
    counts = []

    def read(times):
        for _ in range(times):
            counts.append(len(poresph.read_medium(path)))

    threads = [threading.Thread(target=read, args=(20,)) for _ in range(3)]
    for t in threads:
        t.start()
    read(20)
    for t in threads:
        t.join()
    assert counts == [8 * 8 * 8 + 2 * 3 * 64] * 80


def test_a_damaged_file_raises_medium_error_naming_it(tmp_path):
    bad = tmp_path / "bad.vdb"
    bad.write_bytes(b"not a vdb file at all" * 10)
    with pytest.raises(poresph.MediumError, match="bad.vdb"):
        poresph.read_medium(str(bad))
    assert issubclass(poresph.MediumError, ValueError)
    with pytest.raises(poresph.MediumError):
        poresph.read_medium(str(tmp_path / "missing.vdb"))


def test_write_into_a_missing_directory_raises_and_writes_nothing(tmp_path):
    m = poresph.medium_from_image(np.ones((4, 4, 4), dtype=bool), 1e-4)
    with pytest.raises(poresph.MediumError):
        poresph.write_medium(str(tmp_path / "no" / "m.vdb"), m)
    assert os.listdir(tmp_path) == []


def test_plates_are_determined_by_the_seed_which_is_recorded():
    a, b, c = small_plates(3), small_plates(3), small_plates(4)
    assert np.array_equal(a.pore, b.pore) and np.array_equal(a.positions, b.positions)
    assert not np.array_equal(a.pore, c.pore)
    assert a.info["seed"] == 3 and a.info["generator"] == "poresph.plates"
    params = a.info["generator_params"]
    assert params["seed"] == 3 and params["mode"] == "plates"
    assert params["python"]["arguments"]["porosity"] == 0.7
    assert a.pore.mean() == pytest.approx(params["plates"]["porosity_voxel"])
    assert a.info["porosity"] == pytest.approx(a.pore.mean())


def test_inline_circles_have_the_continuum_porosity_to_voxel_accuracy():
    m = poresph.inline(dim=2, size=[12e-3, 12e-3], dx=0.05e-3, radius=1e-3, pitch=3e-3)
    exact = 1 - math.pi * 1e-3 ** 2 / 3e-3 ** 2
    assert m.info["generator_params"]["inline"]["porosity_continuum"] == pytest.approx(exact)
    assert m.pore.shape == (240, 240)
    assert m.pore.mean() == pytest.approx(m.info["generator_params"]["inline"]["porosity_voxel"])
    # Voxelisation error of the circles' edges: well below its bound 2 pi r (dx / 2) / pitch^2 = 0.017.
    assert m.pore.mean() == pytest.approx(exact, abs=5e-3)


def test_spheres_are_determined_by_the_seed():
    kw = dict(size=[3e-3, 3e-3, 3e-3], dx=0.2e-3, diameter=(1e-3, 1.2e-3), porosity=0.55, sphere_count=40)
    a, b = poresph.spheres(seed=5, **kw), poresph.spheres(seed=5, **kw)
    assert np.array_equal(a.pore, b.pore)
    assert a.info["generator_params"]["spheres"]["porosity_column"] == pytest.approx(0.55, abs=0.01)
    assert a.info["generator_params"]["spheres"]["count"] == 40 and a.info["seed"] == 5


def test_a_generated_medium_goes_to_tortuosity_as_it_is():
    m = small_plates(3)
    r = poresph.tortuosity(m)
    assert r["medium"]["generator"] == "poresph.plates" and r["medium"]["seed"] == 3
    assert r["tau"] > 1.0
    with pytest.raises(ValueError, match="^dx: a Medium carries its own dx"):
        poresph.tortuosity(m, dx=1e-4)


def test_subvoxel_circles_meet_the_exact_value_where_the_staircase_reads_high():
    # The 2-D in-line array at n = 1 - pi/9 and dx = 0.1 mm (RESULTS.md 5.2): cut cells within 1 %
    # of Perrins, McKenzie & McPhedran, the staircase about 4 % high; the choice is recorded.
    pmm = 1.353975
    kw = dict(dim=2, size=[12e-3, 12e-3], dx=0.1e-3, radius=1e-3, pitch=3e-3)
    cut, stair = poresph.inline(subvoxel=True, **kw), poresph.inline(**kw)
    assert cut.info["generator_params"]["subvoxel"] == "on"
    assert stair.info["generator_params"]["subvoxel"] == "off"
    tau_cut = poresph.tortuosity(cut, method="steady")["tau"]
    tau_stair = poresph.tortuosity(stair, method="steady")["tau"]
    assert tau_cut == pytest.approx(pmm, rel=0.01)
    assert tau_stair / pmm - 1 > 0.03
    with pytest.raises(ValueError, match="heun"):  # the explicit step is refused on cut cells
        poresph.tortuosity(cut, method="transient")
