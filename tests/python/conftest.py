# Shared helpers of the Python module's suites: the built tools and a seeded porous image.
import os
import shutil
import subprocess

import numpy as np
import pytest


def tool(name):
    """Path of a built CLI (PORESPH_TOOLS_DIR, set by ctest), or skip the test."""
    root = os.environ.get("PORESPH_TOOLS_DIR", "")
    path = os.path.join(root, name, name)
    if not os.access(path, os.X_OK):
        pytest.skip(f"{name} is not built under PORESPH_TOOLS_DIR={root!r}")
    return path


def run(*args):
    """Runs a CLI, returning its CompletedProcess; fails the test on a non-zero exit."""
    p = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    assert p.returncode == 0, f"{args[0]} exited {p.returncode}: {p.stderr}"
    return p


def porous_labels(shape, seed, solid_fraction=0.3):
    """A label image (0 = pore, 1 = solid) of uncorrelated voxels: percolating at 26-connectivity."""
    rng = np.random.default_rng(seed)
    return (rng.random(shape) < solid_fraction).astype(np.uint8)


def particles(medium):
    """The particle arrays in a canonical order (by position): a medium file stores them in its own."""
    x = medium.positions
    order = np.lexsort((x[:, 2], x[:, 1], x[:, 0]))
    return {"positions": x[order], "kind": medium.kind[order], "volume": medium.volume[order],
            "diffusivity": medium.diffusivity[order]}
