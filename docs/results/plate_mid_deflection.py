"""Mid-span deflection of a coupled run's plate against a constant reference (a closed form).

    python docs/results/plate_mid_deflection.py RUN OUT.png --reference W [--settle S]

RUN: a coupled run's output folder (interface.h5). W: the closed-form deflection [m].
Prints the time average after --settle seconds (default: the second half of the run), its error
against the reference and the passes per window, and writes the history (no filtering)."""

from __future__ import annotations

import argparse
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from mpsfem_analysis.plot import middle_node


def mid_span_history(run: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    with h5py.File(run / "interface.h5", "r") as f:
        middle = middle_node(f["structure/nodes/position"][()], f["structure/nodes/body"][()], 0)
        t = f["structure/result/tick"][()] * 1e-9
        v = f["structure/result/displacement"][:, :, 1]
        iterations = f["windows/iterations"][1:] if "windows/iterations" in f else np.ones(len(t) - 1)
    return t, v[:, middle], iterations


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--reference", type=float, required=True, help="the closed-form deflection [m]")
    parser.add_argument("--settle", type=float, help="average from this time on [s]")
    args = parser.parse_args()
    t, w, iterations = mid_span_history(args.run)
    settle = args.settle if args.settle is not None else 0.5 * t[-1]
    mean = float(w[t >= settle].mean())
    print(f"mean mid-span deflection over {settle:.3f}-{t[-1]:.3f} s: {mean:.4e} m; reference {args.reference:.4e} m; "
          f"error {100 * (mean / args.reference - 1):+.2f}%; passes per window {iterations.mean():.2f} (most {iterations.max()})")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, w * 1e6, lw=1.5, label=f"mpsfem ({args.run.name})")
    ax.axhline(args.reference * 1e6, color="k", ls="--", lw=1, label="closed form")
    ax.axhline(mean * 1e6, color="C1", ls=":", lw=1, label=f"mean after {settle:.2f} s")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("mid-span deflection [µm]")
    ax.set_title("mid-span deflection (structure results at window ends, no filtering)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=120)


if __name__ == "__main__":
    main()
