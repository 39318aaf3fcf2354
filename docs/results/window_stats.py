"""Coupling windows of an implicit coupled run, span by span: passes per window, windows accepted above the
tolerance, and the plate's mid-span deflection and speed.

    python docs/results/window_stats.py RUN --spans 9.02:9.5,9.5:10 [--tolerance TOL]

RUN: a coupled run's output folder (interface.h5; readable while the run writes it). TOL: the coupling tolerance
(default: the case's [coupling.implicit] tolerance, stored in interface.h5). Prints one markdown table row per span
(from its start, exclusive, to its end, inclusive, in simulated seconds)."""

from __future__ import annotations

import argparse
import tomllib
from pathlib import Path

import h5py
import numpy as np

from mpsfem_analysis.plot import middle_node


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("--spans", required=True, help="a:b,c:d,... [s]")
    parser.add_argument("--tolerance", type=float)
    args = parser.parse_args()
    with h5py.File(args.run / "interface.h5", "r", swmr=True) as f:
        seconds = float(f.attrs["seconds_per_tick"])
        case = tomllib.loads(f.attrs["case"].decode() if isinstance(f.attrs["case"], bytes) else str(f.attrs["case"]))
        tolerance = args.tolerance or float(case["coupling"]["implicit"]["tolerance"])
        window_t = f["windows/tick"][()] * seconds
        passes, change = f["windows/iterations"][()], f["windows/change"][()]
        result_t = f["structure/result/tick"][()] * seconds
        middle = middle_node(f["structure/nodes/position"][()], f["structure/nodes/body"][()], 0)
        deflection = f["structure/result/displacement"][:, middle, 1]
        speed = f["structure/result/velocity"][:, middle, 1]
    n = min(len(window_t), len(passes), len(change))
    window_t, passes, change = window_t[:n], passes[:n], change[:n]
    print(f"tolerance {tolerance:g}; record to {window_t[-1]:.3f} s")
    print("| span | windows | passes per window | windows accepted above the tolerance | mid-plate | fastest mid-plate |")
    print("|---|---|---|---|---|---|")
    for span in args.spans.split(","):
        a, b = (float(v) for v in span.split(":"))
        w = (window_t > a + 1e-12) & (window_t <= b + 1e-12)
        r = (result_t > a + 1e-12) & (result_t <= b + 1e-12)
        if not w.any():
            print(f"| {a:g}-{b:g} s | 0 | | | | |")
            continue
        above = change[w] > tolerance
        worst = f", at {change[w][above].min():.1e} to {change[w][above].max():.1e}" if above.any() else ""
        print(f"| {a:g}-{b:g} s | {int(w.sum())} | {passes[w].mean():.1f} (at most {int(passes[w].max())}) "
              f"| {int(above.sum())}{worst} | {1e3 * deflection[r].min():+.1f} to {1e3 * deflection[r].max():+.1f} mm "
              f"| {np.abs(speed[r]).max():.2f} m/s |")


if __name__ == "__main__":
    main()
