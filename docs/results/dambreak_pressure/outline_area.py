"""The fluid's outline area over a fluid-only run, against the particles' own area N l0^2 (issue 29, criterion 7).

    .venv/bin/python docs/results/dambreak_pressure/outline_area.py RUN SPACING [--out FILE.csv]

The outline (mpsfem_analysis.volume.outline_area) is the union of the Delaunay triangles of the fluid particles'
centres whose edges are all shorter than 1.5 l0, grown by half a spacing: on the start lattice of a rectangular
block it is N l0^2 less (1 - pi/4) l0^2. Prints and writes one row per snapshot: t, particles, area / (N l0^2), front x.
"""
import argparse
import pathlib

import numpy as np

from mpsfem_analysis.volume import outline_history


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run", type=pathlib.Path)
    parser.add_argument("spacing", type=float)
    parser.add_argument("--out", type=pathlib.Path)
    args = parser.parse_args()
    try:
        rows = outline_history(args.run, args.spacing)
    except FileNotFoundError as e:
        raise SystemExit(str(e))
    for time, count, ratio, front in rows:
        print(f"t = {time:.4f} s  {int(count)} particles  outline / N l0^2 = {ratio:.4f}  front x = {front:.3f} m")
    if args.out:
        np.savetxt(args.out, rows, delimiter=",", header="t,particles,area_ratio,front_x", comments="",
                   fmt=["%.5f", "%d", "%.5f", "%.4f"])


if __name__ == "__main__":
    main()
