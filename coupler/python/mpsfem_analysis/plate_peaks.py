"""Average peak pressure along the plate for several runs side by side (paper Fig. 14), with the noise.

    python -m mpsfem_analysis.plate_peaks RUN [RUN ...] --out PREFIX [--smooth 0.005]

Each RUN is a plate run's output folder (case.toml, fluid.h5). The impact periods and per-period peaks are
those of `./mpsfem plot` (plot.py: whole wave periods after the ramp and the first
full arrival, cut at the quietest phase). Writes PREFIX.png (mean peak per probe and run, error bars one sample
std over the periods) and PREFIX.md (the table), and prints the table. Two statistics per probe: the raw peak
(no filtering) and the peak of the pressure averaged over a centred window of --smooth seconds (5 ms by
default), which shows how much of a raw peak is a single-sample spike."""

from __future__ import annotations

import argparse
import math
import sys
import textwrap
from pathlib import Path

import numpy as np

from .plot import _plt, impact_periods, peak_pressures, probe_kinds, read_case, read_probes
from .wave_analysis import wave_from_case

MARKDOWN_WIDTH = 120  # the longest prose line of the project's Markdown (tests/test_markdown_lines.py)


def running_mean(series: np.ndarray, window: float) -> np.ndarray:
    """The series averaged over [t - window/2, t + window/2] (time-weighted, so adaptive steps count by length)."""
    t, p = series[:, 0], series[:, 1]
    dt = np.diff(t, prepend=t[0])
    area = np.concatenate([[0.0], np.cumsum(p * dt)])
    time = np.concatenate([[t[0]], t])
    lo = np.interp(t - window / 2, time, area)
    hi = np.interp(t + window / 2, time, area)
    span = np.interp(t + window / 2, time, time) - np.interp(t - window / 2, time, time)
    return np.column_stack([t, np.where(span > 0, (hi - lo) / np.maximum(span, 1e-300), p)])


def run_peaks(run: Path, window: float) -> dict:
    case = read_case(run)
    data = read_probes(run)
    pressures, _ = probe_kinds(case, data)
    wave = wave_from_case(case)
    if not pressures or wave is None:
        raise SystemExit(f"{run}: needs pressure probes and a [wavemaker] in case.toml")
    x_lead = min(float(p["at"][0]) for p in pressures)
    periods = impact_periods([data[p["name"]] for p in pressures], wave, x_lead)
    if not periods:
        raise SystemExit(f"{run}: no complete impact period after the ramp and the first arrival")
    raw = peak_pressures({p["name"]: data[p["name"]] for p in pressures}, periods)
    smooth = peak_pressures({p["name"]: running_mean(data[p["name"]], window) for p in pressures}, periods)
    bodies = case.get("bodies", [])
    underside = min(bodies[0]["start"][1], bodies[0]["end"][1]) - 0.5 * bodies[0]["thickness"] if bodies else math.nan
    clearance = underside - wave.depth
    return {"run": run.name, "spacing": float(case["fluid"]["spacing"]), "s_over_h": clearance / wave.height,
            "periods": periods, "probes": pressures, "raw": raw, "smooth": smooth}


def table(results: list[dict], window: float) -> str:
    caption = (f"Mean peak pressure per impact period [kPa] (sample std over the periods); raw = no filtering, "
               f"{window * 1e3:g} ms = peak of the {window * 1e3:g} ms running mean.")
    lines = [*textwrap.wrap(caption, MARKDOWN_WIDTH), ""]
    head = "| probe | x [m] |" + "".join(f" S/H {r['s_over_h']:.1f} raw | S/H {r['s_over_h']:.1f} {window * 1e3:g} ms |"
                                      for r in results)
    lines += [head, "|" + "---|" * (2 + 2 * len(results))]
    for i, p in enumerate(results[0]["probes"]):
        cells = []
        for r in results:
            for key in ("raw", "smooth"):
                v = r[key][r["probes"][i]["name"]] / 1000
                cells.append(f" {np.mean(v):.2f} ({np.std(v, ddof=1) if len(v) > 1 else float('nan'):.2f}) |")
        lines.append(f"| {p['name']} | {p['at'][0]:.2f} |" + "".join(cells))
    lines.append("")
    for r in results:
        t0, t1 = r["periods"][0][0], r["periods"][-1][1]
        lines.append(f"- {r['run']}: l0 = {r['spacing']:g} m, S/H = {r['s_over_h']:.2f}, {len(r['periods'])} periods "
                     f"from {t0:.3f} to {t1:.3f} s")
    return "\n".join(lines) + "\n"


def figure(results: list[dict], file: Path, window: float) -> None:
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, key, title in ((axes[0], "raw", "raw probe samples (no filtering)"),
                           (axes[1], "smooth", f"peak of the {window * 1e3:g} ms running mean")):
        for r in results:
            x = [float(p["at"][0]) for p in r["probes"]]
            v = [r[key][p["name"]] / 1000 for p in r["probes"]]
            ax.errorbar(x, [np.mean(a) for a in v], yerr=[np.std(a, ddof=1) if len(a) > 1 else 0 for a in v],
                        fmt="o-", capsize=3, label=f"S/H = {r['s_over_h']:.1f} ({len(r['periods'])} periods)")
        ax.set(xlabel="probe x [m] (#1 leading edge .. #11 trailing edge)", title=title)
        ax.title.set_fontsize(9)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("mean peak pressure per period [kPa]")
    axes[0].legend(fontsize=8)
    fig.suptitle("average peak impact pressure on the underside (error bars: one std over the periods)", fontsize=10)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, required=True, help="PREFIX: writes PREFIX.png and PREFIX.md")
    parser.add_argument("--smooth", type=float, default=0.005, help="running-mean window [s] (default 0.005)")
    args = parser.parse_args()
    results = sorted((run_peaks(run, args.smooth) for run in args.runs), key=lambda r: r["s_over_h"])
    text = table(results, args.smooth)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".md").write_text(text)
    figure(results, args.out.with_suffix(".png"), args.smooth)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
