"""Dam break runs against Martin & Moyce (1952): surge front Z(T) and residual column H(tau).

    python docs/results/dambreak.py OUT.png RUN[:LABEL] [RUN[:LABEL] ...] [--width A]

RUN: an output folder of `./mpsfem run fluid-mps/cases/dambreak.toml` (its fluid.h5 with the probes surge_front
and column_height, written every step). A: the column width [m] (default 0.05715, the 2.25 in column).
Experiment (cases/reference/dambreak/, sources in its README): Table 2 (front) and Table 6 (column) as transcribed
in TormodLandet/Ocellaris, and the Fig. 3 front of both column sizes as digitised in pypr/pysph. T = t sqrt(2 g/a),
Z = front / a; tau = t sqrt(g/a), H = column / 2a. Prints, per run, the error at each tabulated time (the run's
record interpolated linearly in time); no filtering."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

DATA = Path(__file__).resolve().parents[2] / "cases" / "reference" / "dambreak"
G = 9.81


def probe(run: Path, name: str) -> tuple[np.ndarray, np.ndarray]:
    with h5py.File(run / "fluid.h5", "r") as f:
        series = f[f"probes/{name}"][()]
    return series[:, 0], series[:, 1]


def errors(t: np.ndarray, v: np.ndarray, when: np.ndarray, expected: np.ndarray) -> np.ndarray:
    inside = when <= t[-1]
    return np.interp(when[inside], t, v) / expected[inside] - 1.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("runs", nargs="+", help="RUN or RUN:LABEL")
    parser.add_argument("--width", type=float, default=0.05715, help="column width a [m]")
    args = parser.parse_args()
    a = args.width
    front_table = np.loadtxt(DATA / "ocellaris_mm_table2_surge_front.txt")
    column_table = np.loadtxt(DATA / "ocellaris_mm_table6_column_height.txt")
    fig, (ax_front, ax_column) = plt.subplots(1, 2, figsize=(11, 4.2))
    ax_front.plot(*front_table.T, "ko", label="Martin & Moyce, Table 2")
    for name, marker in (("pysph_mm_a2.25in_n2_2_fig3.txt", "ks"), ("pysph_mm_a1.125in_n2_2_fig3.txt", "k^")):
        fig3 = np.loadtxt(DATA / name)
        ax_front.plot(*fig3.T, marker, fillstyle="none", label=f"Martin & Moyce, Fig. 3 (a = {name.split('_')[2][1:]})")
    ax_column.plot(*column_table.T, "ko", label="Martin & Moyce, Table 6")
    for item in args.runs:
        run, _, label = item.partition(":")
        label = label or Path(run).name
        t, front = probe(Path(run), "surge_front")
        tc, column = probe(Path(run), "column_height")
        big_t, tau = t * math.sqrt(2 * G / a), tc * math.sqrt(G / a)
        ax_front.plot(big_t, front / a, "-", lw=1, label=label)
        ax_column.plot(tau, column / (2 * a), "-", lw=1, label=label)
        ef = errors(big_t, front / a, front_table[:, 0], front_table[:, 1])
        ec = errors(tau, column / (2 * a), column_table[:, 0], column_table[:, 1])
        print(f"{label}: front error at T = " + ", ".join(f"{x:.2f}: {100 * e:+.1f}%" for x, e in zip(front_table[:, 0], ef)))
        print(f"{label}: column error at tau = " + ", ".join(f"{x:.2f}: {100 * e:+.1f}%" for x, e in zip(column_table[:, 0], ec)))
    ax_front.set(xlabel="T = t sqrt(2g/a)", ylabel="Z = front / a", title="surge front", xlim=(0, 3.5), ylim=(1, 4.5))
    ax_column.set(xlabel="tau = t sqrt(g/a)", ylabel="H = column / 2a", title="residual column", xlim=(0, 3.5),
                  ylim=(0.2, 1.05))
    for ax in (ax_front, ax_column):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
