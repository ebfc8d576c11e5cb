#!/usr/bin/python3
"""Tortuosity of a segmented image held as a NumPy array, with the poresph Python module.

The image is a pack of overlapping solid spheres at seeded random centres, drawn periodically (a
sphere crossing a face comes back through the opposite one), so that it can be measured both as a
column between no-flux walls (the steady estimate, as `sphdiff --steady-only` does) and as one
period of an endless medium (the tensor).

    PYTHONPATH=build/python /usr/bin/python3 examples/python_tortuosity.py [--voxels 40] [--seed 1]
"""
import argparse

import numpy as np

import poresph


def sphere_pack(n, radius, porosity, seed):
    """Bool pore mask of n^3 voxels: solid spheres of `radius` voxels added until `porosity`."""
    rng = np.random.default_rng(seed)
    grid = np.indices((n, n, n)).reshape(3, -1).T + 0.5
    pore = np.ones(n ** 3, dtype=bool)
    while pore.mean() > porosity:
        d = np.abs(grid - rng.random(3) * n)
        d = np.minimum(d, n - d)  # periodic distance
        pore &= (d ** 2).sum(axis=1) > radius ** 2
    return pore.reshape(n, n, n)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--voxels", type=int, default=40, help="voxels along each axis")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    pore = sphere_pack(args.voxels, radius=args.voxels / 8, porosity=0.45, seed=args.seed)
    dx = 10e-6  # 10 um voxels
    column = poresph.tortuosity(pore, dx, method="steady")  # gradient along z, walls on the sides
    cell = poresph.tortuosity(pore, dx, method="tensor", periodic="all")
    print(f"image {pore.shape}, porosity {column['porosity']:.4f} (open {column['porosity_open']:.4f})")
    print(f"column between walls: tau = {column['tau']:.5f}, D_eff,total = {column['d_eff_total']:.4g} m^2/s")
    print("periodic cell: principal tau", " ".join(f"{t:.5f}" for t in cell["tensor"]["principal_tau"]))


if __name__ == "__main__":
    main()
