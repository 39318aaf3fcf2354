"""The fluid's outline area over a fluid-only run, against the particles' own area N l0^2 (issue 29, criterion 7).

    .venv/bin/python docs/results/dambreak_pressure/outline_area.py RUN SPACING [--out FILE.csv]

The outline is the union of the Delaunay triangles of the fluid particles' centres whose edges are all shorter than
1.5 l0, grown by half a spacing (its area + perimeter l0/2 + pi l0^2/4): on the start lattice of a rectangular
block it is exactly N l0^2. Prints and writes one row per snapshot: t, particles, area / (N l0^2), front x.
"""
import argparse
import pathlib

import h5py
import numpy as np
from matplotlib.tri import Triangulation


def outline_area(r: np.ndarray, l0: float) -> float:
    triangles = Triangulation(r[:, 0], r[:, 1]).triangles
    corners = r[triangles]
    edges = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2)
    triangles = triangles[edges.max(axis=1) < 1.5 * l0]
    a, b, c = (r[triangles[:, k]] for k in range(3))
    area = 0.5 * np.abs((b - a)[:, 0] * (c - a)[:, 1] - (c - a)[:, 0] * (b - a)[:, 1]).sum()
    sides = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    unique, count = np.unique(sides, axis=0, return_counts=True)
    boundary = unique[count == 1]
    perimeter = np.linalg.norm(r[boundary[:, 0]] - r[boundary[:, 1]], axis=1).sum()
    return area + 0.5 * l0 * perimeter + np.pi * l0 * l0 / 4


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run", type=pathlib.Path)
    parser.add_argument("spacing", type=float)
    parser.add_argument("--out", type=pathlib.Path)
    args = parser.parse_args()
    snapshots = sorted((args.run / "snapshots").glob("step_*.h5"))
    if not snapshots:
        raise SystemExit(f"{args.run / 'snapshots'}: no snapshots")
    rows = []
    for path in snapshots:
        with h5py.File(path, "r") as f:
            fluid = f["position"][()][f["kind"][()] == 0]
            time = float(f.attrs["time"])
        ratio = outline_area(fluid, args.spacing) / (len(fluid) * args.spacing ** 2)
        rows.append((time, len(fluid), ratio, fluid[:, 0].max()))
        print(f"t = {time:.4f} s  {len(fluid)} particles  outline / N l0^2 = {ratio:.4f}  front x = {fluid[:, 0].max():.3f} m")
    if args.out:
        np.savetxt(args.out, np.array(rows), delimiter=",", header="t,particles,area_ratio,front_x", comments="",
                   fmt=["%.5f", "%d", "%.5f", "%.4f"])


if __name__ == "__main__":
    main()
