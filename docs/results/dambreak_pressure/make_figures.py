"""Right-wall pressure of a dam-break run (cases/dambreak_pressure.toml) against De Courcy et al. 2024.

    .venv/bin/python docs/results/dambreak_pressure/make_figures.py RUN [--out docs/results/dambreak_pressure]

Writes sensors.csv (column t in s, then one column per sensor, y=0.006 ... in Pa, every step, no filtering) and
sensors.png (P = p / (rho g H) against T = t sqrt(g/H), with the reference curves where there are some).
"""
import argparse
import csv
import pathlib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
REFERENCE = HERE.parents[2] / "cases" / "reference" / "dambreak_pressure"
SENSORS = ["y=0.006", "y=0.030", "y=0.060", "y=0.160", "y=0.584"]
REFERENCE_OF = {"y=0.006": "P1", "y=0.030": "P2", "y=0.060": "P3", "y=0.160": "P4"}
H, G, RHO = 0.6, 9.81, 1000.0


def read_reference(name):
    path = REFERENCE / f"decourcy2024_{name}.csv"
    rows = np.loadtxt(path, delimiter=",", skiprows=1)
    if rows.size == 0:
        raise SystemExit(f"{path}: no rows")
    return rows[:, 0], rows[:, 1]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=HERE)
    args = parser.parse_args()
    with h5py.File(args.run / "fluid.h5", "r") as f:
        series = {name: np.asarray(f["probes"][name]) for name in SENSORS}
    t = series[SENSORS[0]][:, 0]
    columns = [series[name][:, 1] for name in SENSORS]
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "sensors.csv", "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(["t"] + SENSORS)
        for k in range(len(t)):
            writer.writerow([f"{t[k]:.6f}"] + [f"{c[k]:.2f}" for c in columns])
    scale_t, scale_p = np.sqrt(G / H), RHO * G * H
    fig, axes = plt.subplots(len(SENSORS), 1, figsize=(8, 2.2 * len(SENSORS)), sharex=True)
    for ax, name, values in zip(axes, SENSORS, columns):
        ax.plot(t * scale_t, values / scale_p, lw=0.6, label="mpsfem (raw, every step)")
        if name in REFERENCE_OF:
            rt, rp = read_reference(REFERENCE_OF[name])
            ax.plot(rt, rp, "k", lw=1.0, label="De Courcy et al. 2024 (delta-SPH)")
        ax.set_ylabel(f"P at {name} m")
        ax.set_ylim(-0.5, 3.0)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", fontsize=8)
    axes[-1].set_xlabel("T = t sqrt(g/H)")
    fig.tight_layout()
    fig.savefig(args.out / "sensors.png", dpi=120)
    print(f"wrote {args.out / 'sensors.csv'} ({len(t)} rows) and {args.out / 'sensors.png'}")


if __name__ == "__main__":
    main()
