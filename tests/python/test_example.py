# examples/python_tortuosity.py runs and prints what poresph.tortuosity gives for its image.
import importlib.util
import os
import re
import subprocess
import sys

import pytest

import poresph

EXAMPLE = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python_tortuosity.py")


def test_example_prints_the_column_tau_and_the_tensor_of_its_image():
    p = subprocess.run([sys.executable, EXAMPLE, "--voxels", "24", "--seed", "3"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    tau = float(re.search(r"column between walls: tau = ([0-9.]+)", p.stdout).group(1))
    principal = [float(t) for t in re.search(r"principal tau ([0-9. ]+)", p.stdout).group(1).split()]
    spec = importlib.util.spec_from_file_location("python_tortuosity", EXAMPLE)
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    pore = example.sphere_pack(24, radius=3, porosity=0.45, seed=3)
    assert pore.mean() <= 0.45
    assert tau == pytest.approx(poresph.tortuosity(pore, 10e-6)["tau"], abs=5e-6)
    cell = poresph.tortuosity(pore, 10e-6, method="tensor", periodic="all")["tensor"]["principal_tau"]
    assert principal == pytest.approx(cell, abs=5e-6)
