"""Tip displacement of a coupled run's body against other codes' curves.

    python -m mpsfem_analysis.compare_tip RUN REFERENCE_GLOB OUT.png [--component x|y] [--body N] [--offset]

RUN: a coupled run's output folder (its interface.h5 holds the structure's displacements per window).
REFERENCE_GLOB: files of rows (t [s], value [m]), comma- or space-separated; with --offset each curve is
taken relative to its first row (for files that hold a coordinate, not a displacement). Prints the peak of
each curve and its time, and writes the figure (no filtering of any curve)."""

from __future__ import annotations

import argparse
import glob
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def load_reference(path: str, offset: bool) -> np.ndarray:
    text = Path(path).read_text().replace(",", " ")
    rows = np.array([[float(v) for v in line.split()] for line in text.splitlines() if line.strip()])
    if offset:
        rows[:, 1] -= rows[0, 1]
    return rows


def tip_history(run: Path, component: int, body: int) -> np.ndarray:
    with h5py.File(run / "interface.h5", "r") as f:
        displacement = f["structure/result/displacement"][()]
        tick = f["structure/result/tick"][()]
        node_body = f["structure/nodes/body"][()]
        seconds_per_tick = float(f.attrs["seconds_per_tick"])
    last_node = np.flatnonzero(node_body == body)[-1]  # the body's `end` node
    return np.column_stack([tick * seconds_per_tick, displacement[:, last_node, component]])


def write_tip_csv(run: Path, out: Path, body: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """out/tip.csv (header t,x,y: s and m of the body's free-end displacement, every structure step); returns them."""
    t, x = tip_history(run, 0, body).T
    y = tip_history(run, 1, body)[:, 1]
    out.mkdir(parents=True, exist_ok=True)
    np.savetxt(out / "tip.csv", np.column_stack([t, x, y]), delimiter=",", header="t,x,y", comments="", fmt="%.6e")
    return t, x, y


def peak(rows: np.ndarray) -> tuple[float, float]:
    """(t, value) of the largest |value| of a curve."""
    k = int(np.argmax(np.abs(rows[:, 1])))
    return float(rows[k, 0]), float(rows[k, 1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("references")
    parser.add_argument("out", type=Path)
    parser.add_argument("--component", choices=["x", "y"], default="x")
    parser.add_argument("--body", type=int, default=0)
    parser.add_argument("--offset", action="store_true")
    args = parser.parse_args()
    component = {"x": 0, "y": 1}[args.component]
    ours = tip_history(args.run, component, args.body)
    curves = {"mpsfem (this run)": ours}
    for path in sorted(glob.glob(args.references)):
        curves[Path(path).stem.split("displacement_")[-1]] = load_reference(path, args.offset)  # the code and paper
    fig, ax = plt.subplots(figsize=(7, 4))
    print(f"{'curve':60s} peak [mm]  at t [s]")
    for name, rows in curves.items():
        when, value = peak(rows)
        print(f"{name:60s} {value * 1e3:9.2f}  {when:.3f}")
        ax.plot(rows[:, 0], rows[:, 1] * 1e3, lw=2.0 if name.startswith("mpsfem") else 1.0, label=name)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"tip {args.component} displacement [mm]")
    ax.set_title(f"{args.run.name}: tip displacement (no filtering)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=120)


if __name__ == "__main__":
    main()
