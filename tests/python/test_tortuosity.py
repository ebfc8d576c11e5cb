# poresph.tortuosity against exact values of the operator and against the CLIs on the same voxels.
import _thread
import json
import math
import threading
import time

import numpy as np
import pytest

import poresph
from conftest import particles, porous_labels, run, tool


def laminate(width, periods, length):
    """2-D pore/solid layers `width` sites thick, parallel to the gradient (y, the last axis)."""
    x = np.arange(2 * width * periods)
    pore = (x % (2 * width)) < width
    return np.repeat(pore[:, None], length, axis=1)


@pytest.mark.parametrize("shape, lateral", [((12, 12, 16), None), ((12, 12, 16), "mirror"),
                                            ((30, 40), None), ((30, 40), "periodic")])
def test_all_pore_image_has_tau_one(shape, lateral):
    # The free diffusivity is the operator's own (M D_e), so an open column's tau is 1 to round-off.
    r = poresph.tortuosity(np.ones(shape, dtype=bool), dx=1e-4, lateral=lateral)
    assert r["connected"] and r["estimates"] == ["steady"]
    assert r["tau"] == pytest.approx(1.0, abs=1e-8)
    assert r["porosity_open"] == pytest.approx(1.0, rel=1e-12)
    assert r["settings"]["lateral"] == (lateral or "walls")


def test_periodic_laminate_tensor_is_the_operators_exact_pair_sum():
    # Cubic spline, h = dx, 2-D: F(r) = -(1/r) dW/dr at r = dx and sqrt(2) dx in the ratio
    # rho = (2 - sqrt 2)^2 / sqrt 2. Per pore site the pair sum along the layers is
    # 2 F1 + 4 F2 - 4 F2 / width (the edge rows miss two diagonal bonds), the free one 2 F1 + 4 F2.
    width = 3
    rho = (2 - math.sqrt(2)) ** 2 / math.sqrt(2)
    exact = (2 + 4 * rho) / (2 + 4 * rho - 4 * rho / width)
    r = poresph.tortuosity(laminate(width, 4, 20), dx=1e-4, method="tensor", periodic="all")
    t = r["tensor"]
    assert t["open_sided_tau"][1] == pytest.approx(exact, rel=1e-8)
    assert t["principal_tau"] == [pytest.approx(exact, rel=1e-8), None]  # no path across the layers
    assert r["estimates"] == ["steady", "tensor"]


def test_tensor_refuses_a_non_periodic_image():
    with pytest.raises(ValueError, match=r"^method: 'tensor' needs a medium periodic along every axis"):
        poresph.tortuosity(laminate(3, 2, 10), dx=1e-4, method="tensor")
    with pytest.raises(ValueError, match=r"^method: 'tensor'.*along y"):
        poresph.tortuosity(laminate(3, 2, 10), dx=1e-4, method="tensor", periodic="lateral")


def test_memory_order_and_views_do_not_change_the_answer():
    labels = porous_labels((14, 12, 18), seed=5)
    c = poresph.tortuosity(np.ascontiguousarray(labels), dx=1e-4, pore_value=0)
    f = poresph.tortuosity(np.asfortranarray(labels), dx=1e-4, pore_value=0)
    assert c["tau"] == f["tau"] and c["n_fluid"] == f["n_fluid"]
    assert c["python"]["arguments"]["image"]["order"] == "C"
    assert f["python"]["arguments"]["image"]["order"] == "F"
    big = porous_labels((28, 12, 18), seed=9)
    strided = poresph.tortuosity(big[::2], dx=1e-4, pore_value=0)
    copied = poresph.tortuosity(np.array(big[::2]), dx=1e-4, pore_value=0)
    assert strided["python"]["arguments"]["image"]["order"] == "strided"
    assert strided["tau"] == copied["tau"]


def test_dtypes_and_rules_select_the_same_voxels():
    labels = porous_labels((12, 12, 14), seed=2)
    ref = poresph.tortuosity(labels == 0, dx=1e-4)["tau"]
    grey = labels.astype(np.float32) * 200.0 + 10.0  # pore 10, solid 210
    assert poresph.tortuosity(grey, dx=1e-4, threshold=100.0, pore_below=True)["tau"] == ref
    assert poresph.tortuosity(-grey.astype(">f8"), dx=1e-4, threshold=-100.0, pore_above=True)["tau"] == ref
    assert poresph.tortuosity(labels.astype(np.int16) + 7, dx=1e-4, pore_value=7)["tau"] == ref


def test_steady_tau_and_report_equal_mkmedium_image_and_sphdiff(tmp_path):
    labels = np.asfortranarray(porous_labels((16, 14, 12), seed=11))
    npy = tmp_path / "sample.npy"
    np.save(npy, labels)
    run(tool("mkmedium"), "--image", npy, "--pore-value", "0", "--dx", "50um", "--axis", "x",
        "-o", tmp_path / "m.vdb", "-q")
    run(tool("sphdiff"), tmp_path / "m.vdb", "--steady-only", "--quiet", "--report", tmp_path / "r.json")
    cli = json.loads((tmp_path / "r.json").read_text())
    py = poresph.tortuosity(labels, dx=50e-6, pore_value=0, axis="x")
    assert py["tau"] == pytest.approx(cli["tau"], rel=1e-9, abs=0)
    assert py["tau_steady"] == pytest.approx(cli["tau_steady"], rel=1e-9, abs=0)
    assert py["n_fluid"] == cli["n_fluid"]
    assert py["porosity_open"] == pytest.approx(cli["porosity_open"], rel=1e-12)  # summed in another order
    assert set(py) == set(cli) | {"python"}  # report.json's fields, and the call's provenance
    assert set(py["settings"]) == set(cli["settings"]) and set(py["medium"]) == set(cli["medium"])
    assert py["poresph_version"] == poresph.__version__
    assert py["command_line"].startswith("poresph.tortuosity(")
    assert py["python"]["arguments"]["pore_value"] == 0 and py["python"]["arguments"]["axis"] == "x"
    # The medium itself is mkmedium's, particle for particle.
    cli_medium = poresph.read_medium(str(tmp_path / "m.vdb"))
    py_medium = poresph.medium_from_image(labels, 50e-6, pore_value=0, axis="x")
    cli_particles, py_particles = particles(cli_medium), particles(py_medium)
    for field in cli_particles:  # the file stores positions as float offsets within their voxel
        assert np.allclose(cli_particles[field], py_particles[field], rtol=0, atol=1e-15), field
    assert np.array_equal(cli_medium.solid, py_medium.solid)


def test_transient_method_fits_tau_and_agrees_with_the_steady_estimate():
    r = poresph.tortuosity(porous_labels((12, 12, 24), seed=3), dx=1e-4, pore_value=0, method="transient")
    assert r["estimates"] == ["transient", "steady"]
    assert len(r["series"]) == 30 and r["tv_chosen"] is not None and r["tau_rule"]["met"]
    assert abs(r["steady_relative_difference"]) < 0.05  # README: a few per cent once tau has settled
    short = poresph.tortuosity(porous_labels((12, 12, 24), seed=3), dx=1e-4, pore_value=0, method="transient",
                               tv=[0.1, 0.2])
    assert [p["tv"] for p in short["series"]] == [0.1, 0.2]
    assert r["outputs"] == {"series_csv": None, "profiles_csv": None, "snapshots": []}


def test_no_percolating_path_gives_tau_none_and_a_warning():
    pore = np.ones((10, 10, 12), dtype=bool)
    pore[:, :, 6] = False  # a solid layer across the column
    pore[:, :, 0] = True
    with pytest.warns(UserWarning, match="no open path"):
        r = poresph.tortuosity(pore, dx=1e-4)
    assert r["connected"] is False and r["tau"] is None


def test_an_image_file_reads_as_its_array_with_crop_coarsening_and_raw_layout(tmp_path):
    # The path of a .npy or raw file goes through mkmedium --image's readers: the same medium as
    # the array; crop= and coarsen= act as --crop and --coarsen; raw_dims/raw_type as --raw-*.
    labels = porous_labels((14, 12, 16), seed=4).astype(np.uint16)
    npy, raw = tmp_path / "labels.npy", tmp_path / "labels.raw"
    np.save(npy, labels)
    labels.ravel(order="F").astype("<u2").tofile(raw)  # x fastest
    from_array = poresph.medium_from_image(labels, 1e-4, pore_value=1)
    for m in (poresph.medium_from_image(npy, 1e-4, pore_value=1),
              poresph.medium_from_image(str(raw), 1e-4, pore_value=1, raw_dims=(14, 12, 16), raw_type="u16")):
        assert np.array_equal(m.pore, from_array.pore)
        assert m.info["porosity_open"] == from_array.info["porosity_open"]
    cropped = poresph.medium_from_image(npy, 1e-4, pore_value=1, crop=((2, 12), (0, 8), (1, 15)))
    assert np.array_equal(cropped.pore, poresph.medium_from_image(labels[2:12, 0:8, 1:15], 1e-4, pore_value=1).pore)
    assert cropped.info["generator_params"]["python"]["arguments"]["crop"] == [[2, 12], [0, 8], [1, 15]]
    coarse = poresph.medium_from_image(labels, 1e-4, pore_value=1, coarsen="2")
    assert coarse.pore.shape == (7, 6, 8) and coarse.dx == pytest.approx(2e-4)
    r_file = poresph.tortuosity(npy, 1e-4, pore_value=1)
    assert r_file["tau"] == poresph.tortuosity(labels, 1e-4, pore_value=1)["tau"]
    assert r_file["python"]["arguments"]["image"]["path"] == str(npy)
    with pytest.raises(ValueError, match="^dx"):  # a .npy file carries no voxel size
        poresph.medium_from_image(npy, pore_value=1)
    with pytest.raises(ValueError, match="^raw_type"):
        poresph.medium_from_image(npy, 1e-4, pore_value=1, raw_type="u8")
    with pytest.raises(ValueError, match="missing.npy"):
        poresph.medium_from_image(tmp_path / "missing.npy", 1e-4, pore_value=1)


def test_ctrl_c_stops_a_long_run_and_the_module_still_works():
    # Heun to T_v = 0.6 on 40 x 40 x 120 voxels: tens of seconds. A simulated Ctrl-C after 0.5 s.
    labels = porous_labels((40, 40, 120), seed=5)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        poresph.tortuosity(labels, dx=1e-4, pore_value=0, method="transient", threads=1)
    timer.join()
    assert time.monotonic() - start < 5.0
    r = poresph.tortuosity(porous_labels((10, 10, 16), seed=3), dx=1e-4, pore_value=0)
    assert r["connected"] and r["tau"] > 1.0
