"""The flexible plate beside the rigid one (paper section 3.3, Fig. 16): mid-plate displacement and the pressure at
one probe, with per-period peak and impact duration.

    python -m mpsfem_analysis.flexible_vs_rigid RIGID_RUN FLEXIBLE_RUN --out PREFIX [--probe p6] [--level 0.1] \
        [--smooth 0.005] [--windows T0:T1,T0:T1,...] [--csv IMPACTS_CSV]

RIGID_RUN: a fluid-only plate run (fluid.h5); FLEXIBLE_RUN: the coupled run of the same scene (fluid.h5 and
interface.h5). Impact periods are those of `./mpsfem plot` (plot.py), taken over
the time both runs cover, or with --windows the given time windows, one impact each (runs that cover only the first
impacts, while the wave is still ramping in). Per window: the peak pressure at the probe, of the raw samples and of
their --smooth running mean (plate_peaks.py), and the impact duration, the length of the stretch around the
running mean's peak over which it stays above --level times that peak (default 0.1). Writes PREFIX.png
(displacement, raw pressure and running-mean pressure histories) and PREFIX.md (the table), and prints the table.
With --csv, one row per plate and window goes into IMPACTS_CSV (IMPACTS_HEADER), replacing the rows of the
runs' spacing and keeping those of other spacings (docs/results/plate_flexible/impacts.csv holds them all)."""

from __future__ import annotations

import argparse
import csv
import sys
import textwrap
from pathlib import Path

import numpy as np

from .plate_peaks import MARKDOWN_WIDTH, running_mean
from .plot import _plt, impact_periods, middle_node, read_body_displacements, read_case, read_probes
from .wave_analysis import wave_from_case


def mid_displacement(run: Path) -> np.ndarray:
    """(t, v) of the structure node nearest the middle of the first body, at accepted window ends."""
    record = read_body_displacements(run / "interface.h5")
    node = middle_node(record["nodes"], record["body"], 0)
    return np.column_stack([record["t"], record["displacement"][:, node, 1]])


def read_pair(rigid: Path, flexible: Path, probe: str) -> tuple[dict, dict[str, np.ndarray]]:
    """The flexible run's case, and both runs' (t, p) at the probe up to where the shorter one ends."""
    runs = {"rigid": read_probes(rigid), "flexible": read_probes(flexible)}
    end = min(float(r[probe][-1, 0]) for r in runs.values())
    return read_case(flexible), {name: r[probe][r[probe][:, 0] <= end] for name, r in runs.items()}


def wave_periods(case: dict, common: dict[str, np.ndarray]) -> list[tuple[float, float]]:
    """The impact periods of `./mpsfem plot` over both records: wave periods from the wave's arrival at the
    leading probe once it is ramped in."""
    x_lead = min(float(p["at"][0]) for p in case["probes"] if p["type"] == "pressure")
    return impact_periods([common["rigid"], common["flexible"]], wave_from_case(case), x_lead)


def impacts(series: np.ndarray, periods: list[tuple[float, float]], level: float) -> tuple[np.ndarray, np.ndarray]:
    """Per period: the peak and the impact duration (time around the peak with p > level * peak)."""
    peaks, durations = [], []
    t, p = series[:, 0], series[:, 1]
    for t0, t1 in periods:
        inside = np.flatnonzero((t >= t0) & (t < t1))
        k = inside[np.argmax(p[inside])]
        above = p > level * p[k]
        lo, hi = k, k
        while lo > inside[0] and above[lo - 1]:
            lo -= 1
        while hi < inside[-1] and above[hi + 1]:
            hi += 1
        peaks.append(p[k])
        durations.append(t[hi] - t[lo])
    return np.array(peaks), np.array(durations)


IMPACTS_HEADER = ("plate", "spacing", "period_start", "peak_5ms_kpa", "duration_ms", "raw_peak_kpa")


def impact_rows(spacing: float, common: dict[str, np.ndarray], periods: list[tuple[float, float]],
                level: float) -> list[dict]:
    """Rows of IMPACTS_HEADER, per plate and window: the peaks of the 5 ms running mean and of the raw samples,
    and the running mean's impact duration."""
    rows = []
    for plate, series in common.items():
        raw, _ = impacts(series, periods, level)
        peak, duration = impacts(running_mean(series, 0.005), periods, level)
        for (t0, _), r, p, d in zip(periods, raw, peak, duration):
            rows.append({"plate": plate, "spacing": f"{spacing:g}", "period_start": f"{t0:.4f}",
                         "peak_5ms_kpa": f"{p / 1e3:.4f}", "duration_ms": f"{d * 1e3:.2f}",
                         "raw_peak_kpa": f"{r / 1e3:.4f}"})
    return rows


def write_impacts_csv(file: Path, spacing: float, rows: list[dict]) -> None:
    """The rows of this spacing in place of the file's earlier ones of it; other spacings' rows are kept."""
    kept = []
    if file.exists():
        with open(file, newline="") as f:
            reader = csv.DictReader(f)
            if tuple(reader.fieldnames or ()) != IMPACTS_HEADER:
                raise SystemExit(f"{file}: header {reader.fieldnames}, expected {','.join(IMPACTS_HEADER)}")
            kept = [r for r in reader if float(r["spacing"]) != spacing]
    ordered = sorted(kept + rows, key=lambda r: (-float(r["spacing"]), r["plate"] != "rigid", float(r["period_start"])))
    file.parent.mkdir(parents=True, exist_ok=True)
    with open(file, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=IMPACTS_HEADER, lineterminator="\n")
        writer.writeheader()
        writer.writerows(ordered)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rigid", type=Path)
    parser.add_argument("flexible", type=Path)
    parser.add_argument("--out", type=Path, required=True, help="PREFIX: writes PREFIX.png and PREFIX.md")
    parser.add_argument("--probe", default="p6")
    parser.add_argument("--level", type=float, default=0.1, help="fraction of the peak that bounds an impact")
    parser.add_argument("--windows", help="T0:T1,T0:T1,...: one impact per window [s], instead of the wave periods")
    parser.add_argument("--smooth", type=float, default=0.005, help="running-mean window [s] (default 0.005)")
    parser.add_argument("--csv", type=Path, help="IMPACTS_CSV: per plate and window, the rows of the runs' spacing")
    args = parser.parse_args()
    case, common = read_pair(args.rigid, args.flexible, args.probe)
    end = min(float(series[-1, 0]) for series in common.values())
    if args.windows is None:
        periods = wave_periods(case, common)
    else:
        periods = [tuple(float(v) for v in w.split(":")) for w in args.windows.split(",")]
        late = [w for w in periods if w[1] > end + 1e-9]
        if late:
            sys.exit(f"--windows: {late[0][0]:g}:{late[0][1]:g} ends after {end:g} s, where one of the runs ends")
    kind = "given windows" if args.windows else "impact periods"
    ms = f"{args.smooth * 1e3:g} ms"
    caption = (f"Probe {args.probe}, per window: the peak pressure of the raw samples and of their {ms} running mean, "
               f"and the impact duration (the {ms} mean above {args.level:g} of its peak: raw samples are single-step "
               f"spikes); mean (sample std) over {len(periods)} {kind}"
               + (": " + ", ".join(f"{a:.3f}-{b:.3f} s" for a, b in periods) + "." if periods else "."))
    lines = [*textwrap.wrap(caption, MARKDOWN_WIDTH), "",
             f"| plate | raw peak [kPa] | {ms} peak [kPa] | duration [ms] |", "|---|---|---|---|"]
    smooth = {name: running_mean(series, args.smooth) for name, series in common.items()}
    std = lambda a: np.std(a, ddof=1) if len(a) > 1 else float("nan")
    for name, series in common.items():
        if periods:
            raw, _ = impacts(series, periods, args.level)
            peak, duration = impacts(smooth[name], periods, args.level)
            lines.append(f"| {name} | {np.mean(raw) / 1e3:.2f} ({std(raw) / 1e3:.2f}) | "
                         f"{np.mean(peak) / 1e3:.2f} ({std(peak) / 1e3:.2f}) | "
                         f"{np.mean(duration) * 1e3:.0f} ({std(duration) * 1e3:.0f}) |")
    text = "\n".join(lines) + "\n"
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    mid = mid_displacement(args.flexible)
    axes[0].plot(mid[:, 0], mid[:, 1] * 1e3, lw=0.8)
    axes[0].set_ylabel("mid-plate v [mm]")
    axes[0].set_title("flexible plate: vertical displacement of the middle node (window ends)", fontsize=9)
    # The raw samples' single-step spikes are ten times the running mean's peaks: each gets its own panel.
    for (name, series), colour in zip(common.items(), ("C0", "C1")):
        axes[1].plot(series[:, 0], series[:, 1] / 1e3, lw=0.4, color=colour, alpha=0.6, label=name)
        axes[2].plot(smooth[name][:, 0], smooth[name][:, 1] / 1e3, lw=0.8, color=colour, label=name)
    titles = (f"pressure at {args.probe}: raw samples (grey: window cuts)",
              f"pressure at {args.probe}: {ms} running mean of the samples")
    for ax, title in zip(axes[1:], titles):
        for t0, _ in periods:
            ax.axvline(t0, color="0.7", lw=0.4)
        ax.set_ylabel(f"{args.probe} [kPa]")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=8, loc="upper left")
    axes[2].set_xlabel("t [s]")
    start = max(float(series[0, 0]) for series in common.values())
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.set_xlim(start, end)  # the time both runs cover
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out.with_suffix(".png"), dpi=120)
    plt.close(fig)
    args.out.with_suffix(".md").write_text(text)
    print(text)
    if args.csv:
        write_impacts_csv(args.csv, float(case["fluid"]["spacing"]), impact_rows(float(case["fluid"]["spacing"]),
                                                                                common, periods, args.level))
        print(f"impacts of l0 = {case['fluid']['spacing']:g} m in {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
