"""Tip displacement of a coupled run's body against other codes' curves.

    python -m mpsfem_analysis.compare_tip RUN REFERENCE_GLOB OUT.png [--component x|y] [--body N] [--offset]

RUN: a coupled run's output folder (its interface.h5 holds the structure's displacements per window).
REFERENCE_GLOB: files of rows (t [s], value [m]), comma- or space-separated; with --offset each curve is
taken relative to its first row (for files that hold a coordinate, not a displacement). Prints the peak of
each curve and its time, and writes the figure (no filtering of any curve)."""

from __future__ import annotations

import argparse
import glob
import tomllib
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


def end_history(run: Path, body: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(t, x, y, rotation) of the body's `end` node (its axis's free end) over the structure steps of a run."""
    with h5py.File(run / "interface.h5", "r") as f:
        displacement = f["structure/result/displacement"][()]
        tick = f["structure/result/tick"][()]
        node_body = f["structure/nodes/body"][()]
        seconds_per_tick = float(f.attrs["seconds_per_tick"])
    end = displacement[:, np.flatnonzero(node_body == body)[-1], :]
    return tick * seconds_per_tick, end[:, 0], end[:, 1], end[:, 2]


def tip_history(run: Path, component: int, body: int) -> np.ndarray:
    """Rows (t, displacement) of the body's axis at its free end, component 0 (x) or 1 (y)."""
    t, x, y, _ = end_history(run, body)
    return np.column_stack([t, (x, y)[component]])


def corner_history(run: Path, body: int, side: str) -> np.ndarray:
    """Rows (t, x, y) of the displacement of a corner of the body's free end: the end section's point half the
    body's thickness (from the run's case.toml) to the `side` ("left" or "right") of its axis, looking from its
    `start` to its `end`. The section turns rigidly with the end node's rotation (the beam's plane sections)."""
    if side not in ("left", "right"):
        raise ValueError(f"corner side {side!r}: expected 'left' or 'right'")
    with open(run / "case.toml", "rb") as f:
        spec = tomllib.load(f)["bodies"][body]
    axis = np.subtract(spec["end"], spec["start"], dtype=float)
    axis /= np.linalg.norm(axis)
    left = np.array([-axis[1], axis[0]])
    offset = 0.5 * float(spec["thickness"]) * (left if side == "left" else -left)
    t, x, y, rotation = end_history(run, body)
    c, s = np.cos(rotation), np.sin(rotation)
    return np.column_stack([t, x + c * offset[0] - s * offset[1] - offset[0], y + s * offset[0] + c * offset[1] - offset[1]])


def write_tip_csv(run: Path, out: Path, body: int = 0, corner: str | None = None, name: str = "tip.csv"
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """out/<name> (header t,x,y: s and m of the body's free-end displacement, every structure step): of its axis, or
    with `corner` ("left" / "right") of that corner of its end (corner_history); returns them."""
    if corner is None:
        t, x, y, _ = end_history(run, body)
    else:
        t, x, y = corner_history(run, body, corner).T
    out.mkdir(parents=True, exist_ok=True)
    np.savetxt(out / name, np.column_stack([t, x, y]), delimiter=",", header="t,x,y", comments="", fmt="%.6e")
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
