"""The elastic obstacle's top against the four reference codes (issue 29, criterion 6).

    .venv/bin/python docs/results/elastic_obstacle/make_tip.py RUN [--out docs/results/elastic_obstacle]

RUN: the output folder of `./mpsfem run cases/elastic_obstacle.toml`. Writes tip.csv (t,x,y: s and m of the
displacement of the plate's top-left corner, the point the four codes report, every structure step: the beam's end
node turned with its rotation by half the plate's thickness upstream), tip_axis.csv (the same for the end node, the
plate's axis), tip.png (x with the four codes) and prints the peaks of x and their times against the codes' peaks
and their mean.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mpsfem_analysis.compare_tip import write_tip_csv  # noqa: E402  (the free end as every figure reads it)

CORNER = "left"  # the upstream face, left of the plate's axis from its foot to its top: the codes' top-left corner

HERE = pathlib.Path(__file__).resolve().parent

REFERENCE = HERE.parents[2] / "cases" / "reference" / "elastic_obstacle"
PREFIX = "sun_2019_dam_breaking_flow_impacting_an_elastic_plate_x_displacement_"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=HERE)
    args = parser.parse_args()
    axis_t, axis_x, _ = write_tip_csv(args.run, args.out, name="tip_axis.csv")
    t, x, y = write_tip_csv(args.run, args.out, corner=CORNER)
    fig, ax = plt.subplots(figsize=(7, 4))
    peaks = []
    paths = sorted(REFERENCE.glob(PREFIX + "*.csv"))
    if len(paths) != 4:
        raise SystemExit(f"{REFERENCE}: expected the four codes' curves, found {len(paths)}")
    for path in paths:
        rows = np.loadtxt(path, delimiter=",")
        if rows.size == 0:
            raise SystemExit(f"{path}: no rows")
        k = int(np.argmax(rows[:, 1]))
        peaks.append(rows[k, 1])
        name = path.stem[len(PREFIX):]
        print(f"{name}: peak {rows[k, 1] * 1e3:.1f} mm at {rows[k, 0]:.3f} s")
        ax.plot(rows[:, 0], rows[:, 1] * 1e3, lw=1, label=name)
    ax.plot(t, x * 1e3, "k", lw=1.2, label="mpsfem, top-left corner")
    ax.plot(axis_t, axis_x * 1e3, "k:", lw=1.0, label="mpsfem, axis")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("top x [mm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out / "tip.png", dpi=120)
    k = int(np.argmax(x))
    mean = float(np.mean(peaks))
    a = int(np.argmax(axis_x))
    print(f"mpsfem's axis: peak {axis_x[a] * 1e3:.1f} mm at {axis_t[a]:.3f} s ({axis_x[a] / mean - 1:+.1%})")
    print(f"mpsfem's corner: peak {x[k] * 1e3:.1f} mm at {t[k]:.3f} s, reached {t[-1]:.3f} s; the codes' mean peak "
          f"{mean * 1e3:.1f} mm (asked: within 10%, at 0.20-0.28 s): {x[k] / mean - 1:+.1%}")


if __name__ == "__main__":
    main()
