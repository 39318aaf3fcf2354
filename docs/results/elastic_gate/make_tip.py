"""The elastic gate's free end against the three reference codes (issue 29, criterion 5).

    .venv/bin/python docs/results/elastic_gate/make_tip.py RUN [--out docs/results/elastic_gate]

RUN: the output folder of `./mpsfem run cases/elastic_gate.toml`. Writes tip.csv (t,x,y: s and m of the free
end's displacement, every structure step), tip.png (x and y with the references) and prints the peak of x and
how far x leaves the band of the three references widened by 5 mm over 0-0.4 s (a curve that ends
early held at its last value).
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mpsfem_analysis.compare_tip import write_tip_csv  # noqa: E402  (the free end as every figure reads it)

HERE = pathlib.Path(__file__).resolve().parent

REFERENCE = HERE.parents[2] / "cases" / "reference" / "elastic_gate"
CODES = {
    "Antoci et al. 2007 (SPH)": ("Antoci_{}.txt", True),
    "Khayyer et al. 2018 (ISPH-SPH)": ("ng_2020_elastic_dam_break_{}_displacement_khayyer_2018_isph_sph.csv", False),
    "Yang et al. 2012 (SPH-FEM)": ("ng_2020_elastic_dam_break_{}_displacement_yang_2012_sph_fem.csv", False),
}


def reference(pattern, component, offset):
    path = REFERENCE / pattern.format(component)
    rows = np.loadtxt(path, delimiter="," if path.suffix == ".csv" else None)
    if rows.size == 0:
        raise SystemExit(f"{path}: no rows")
    if offset:
        rows[:, 1] -= rows[0, 1]
    return rows


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=HERE)
    args = parser.parse_args()
    t, x, y = write_tip_csv(args.run, args.out)
    fig, axes = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    band_lo, band_hi = np.full_like(t, np.inf), np.full_like(t, -np.inf)
    for name, (pattern, offset) in CODES.items():
        for ax, component in zip(axes, "xy"):
            rows = reference(pattern, component, offset)
            ax.plot(rows[:, 0], rows[:, 1] * 1e3, lw=1, label=name)
            if component == "x":
                # A curve that ends early (Yang et al.'s at 0.355 s) is held at its last value.
                curve = np.interp(t, rows[:, 0], rows[:, 1])
                band_lo, band_hi = np.minimum(band_lo, curve), np.maximum(band_hi, curve)
    axes[0].plot(t, x * 1e3, "k", lw=1.2, label="mpsfem")
    axes[1].plot(t, y * 1e3, "k", lw=1.2, label="mpsfem")
    axes[0].set_ylabel("free end x [mm]")
    axes[1].set_ylabel("free end y [mm]")
    axes[1].set_xlabel("t [s]")
    axes[0].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out / "tip.png", dpi=120)
    covered = np.isfinite(band_lo) & (t <= 0.4)
    outside = np.maximum(band_lo[covered] - 0.005 - x[covered], x[covered] - band_hi[covered] - 0.005)
    worst = int(np.argmax(outside))
    k = int(np.argmax(x))
    print(f"peak x {x[k] * 1e3:.1f} mm at {t[k]:.3f} s (asked: 39-50 mm); x at 0.2/0.3/0.4 s: "
          + " / ".join(f"{np.interp(s, t, x) * 1e3:.1f}" for s in (0.2, 0.3, 0.4))
          + f" mm; furthest outside the references' band + 5 mm: {max(outside.max(), 0.0) * 1e3:.1f} mm over "
          f"{covered.sum()} structure steps (at {t[covered][worst]:.3f} s)")


if __name__ == "__main__":
    main()
