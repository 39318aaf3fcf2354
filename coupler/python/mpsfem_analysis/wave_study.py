"""`./mpsfem study waves`: wave height, phase, period and reflection of the numerical wave tank against
cost, per particle spacing and time-step setting (paper section 3.1).

Each (case, dt setting) runs fluid-only into OUTPUT/<case>-<setting>/run/ from a modified copy of the case
(OUTPUT/<case>-<setting>/case.toml: [time] end from --end, and the time step). A run is skipped when its
done.json says it reached at least the requested end (or its fluid.h5 already covers it), so a study that
stopped goes on where it left off; a run that failed is kept as it is (delete its folder to run it again).
The table (OUTPUT/wave_study.md and .csv) and the plot (OUTPUT/wave_study.png) are written from what the
runs left, for every run in OUTPUT (also those of earlier invocations with other cases or settings).

dt settings: `fixed` (the case's [time] dt), a number (that fixed dt), `adaptive` ([fluid]
adaptive_time_step = true: dt = min(case dt, courant/2 l0 / v_max)) or `adaptive:DT` (adaptive, at most DT).

Figures per run (conventions in wave_analysis.py): over the steady window at a gauge (the latest whole number
of periods ending at the run's last time, from the fully faded-in wave plus half a period, t_r + x/c_g + T/2),
the first harmonic of eta = level - d fitted at the wavemaker's period gives the height 2|A1| (error against
the wavemaker's target H, which Biesel's stroke is set to give) and the phase lag (minus k x: linear theory's
eta = H/2 cos(k x - w t)); the period from the drift of the first harmonic's phase over the window's periods; the
reflection coefficient from the two-gauge separation over the window of the farther gauge.

Cost: each run's own wall time per simulated second (its timed pieces), and, where `./mpsfem bench waves` has
measured the study (OUTPUT/wave_cost.json, wave_cost.py), that benchmark's figure, which compares settings on
one machine from one state; the plot uses it where it covers every row.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
import tomllib
from pathlib import Path

import h5py
import numpy as np
import tomli_w

from mpsfem_launch.run import INTERRUPTED, run_case, say
from mpsfem_launch.scene import ROOT

from .wave_analysis import (
    fit_harmonics,
    phase_drift_period,
    phase_error,
    reflection_from_gauges,
    steady_window,
    wave_from_case,
)

DEFAULT_CASES = ("cases/wave_tank_dx0.015.toml", "cases/wave_tank_dx0.01.toml", "cases/wave_tank_dx0.0075.toml")
# The paper's fixed step and the cases' own Courant-limited one (dt <= 1e-3 s): the trade the study measures.
DEFAULT_DT = ("2e-4", "adaptive:0.001")
DEFAULT_GAUGE = "gauge_3.5"
DEFAULT_PAIR = ("gauge_3.0", "gauge_4.0")
COST_FILE = "wave_cost.json"  # written by `./mpsfem bench waves` (wave_cost.py)


def parse_dt(setting: str, case_dt: float) -> tuple[str, bool, float]:
    """(label, adaptive, dt) of one --dt item."""
    s = setting.strip()
    if s == "fixed":
        return f"dt{case_dt:g}", False, case_dt
    if s == "adaptive":
        return "adaptive", True, case_dt
    if s.startswith("adaptive:"):
        dt = float(s.split(":", 1)[1])
        return f"adaptive{dt:g}", True, dt
    try:
        dt = float(s)
    except ValueError:
        raise ValueError(f"--dt: '{setting}': expected fixed, adaptive, adaptive:DT or a time step in seconds") from None
    if not dt > 0:
        raise ValueError(f"--dt: '{setting}': the time step must be positive")
    return f"dt{dt:g}", False, dt


# What h5py raises on a record that is missing, lacks a dataset, or was left half-written by a killed writer
# (RuntimeError): each reader below then takes it as no record.
UNREADABLE = (OSError, KeyError, RuntimeError)


def read_fluid(path: Path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    with h5py.File(path, "r", swmr=True) as f:
        steps = f["steps"][()] if "steps" in f else np.zeros((0, 7))
        probes = {name: f["probes"][name][()] for name in f["probes"]} if "probes" in f else {}
    return steps, probes


def _covered_end(run: Path) -> float:
    try:
        steps, _ = read_fluid(run / "fluid.h5")
    except UNREADABLE:
        return -math.inf
    return float(steps[-1, 0]) if len(steps) else -math.inf


def _last_snapshot_time(run: Path) -> float | None:
    """The time of the newest particle snapshot, where a resumed run goes on from; None without one."""
    snapshots = sorted((run / "snapshots").glob("step_*.h5"))
    if not snapshots:
        return None
    try:
        with h5py.File(snapshots[-1], "r") as f:
            return float(f.attrs["time"])
    except UNREADABLE:
        return None


def _fluid_threads() -> int:
    """The OpenMP threads the fluid runs on: a wall time means little without them."""
    return int(os.environ.get("OMP_NUM_THREADS") or os.cpu_count() or 1)


def setting_variant(case: dict, name: str, adaptive: bool, dt: float, end: float) -> dict:
    """A copy of the case that runs as `name` with this time-step setting up to `end` (its output folder is the
    caller's)."""
    variant = json.loads(json.dumps(case))  # deep copy
    variant.setdefault("run", {})["name"] = name
    variant["run"].pop("output", None)
    variant["fluid"]["adaptive_time_step"] = adaptive
    variant["time"]["dt"] = dt
    variant["time"]["end"] = end
    return variant


def _run_one(case: dict, setting: str, end: float, folder: Path) -> dict:
    """Runs one setting into folder/run, or resumes it from its last snapshot where an earlier session was cut
    short. Each invocation's wall time and the simulated span it covered go into folder/timing.json, so the wall
    time per simulated second counts only what was timed (a killed invocation's time is lost, not guessed)."""
    case_dt = float(case["time"]["dt"])
    label, adaptive, dt = parse_dt(setting, case_dt)
    done, timing_file, run = folder / "done.json", folder / "timing.json", folder / "run"
    if done.exists():
        summary = json.loads(done.read_text())
        code = summary.get("exit", 0)
        failed = code not in (0, INTERRUPTED)  # a run that stopped itself would stop again
        if failed or (code == 0 and summary.get("end", -math.inf) >= end - 1e-9):
            return summary
    timing = json.loads(timing_file.read_text()) if timing_file.exists() else []
    covered = _covered_end(run)
    code = 0
    if covered < end - 0.5 * dt:
        folder.mkdir(parents=True, exist_ok=True)
        variant = setting_variant(case, folder.name, adaptive, dt, end)
        # Snapshots, a study's restart points from one session to the next, keep the case's interval in simulated
        # time: the wave cases' 2500 steps (0.5 s at 2e-4 s) would be 2.5 s at 1e-3 s, 40 min of work at 0.0075 m.
        every = int(case["fluid"].get("output_every", 0))
        if every > 0:
            variant["fluid"]["output_every"] = max(1, round(every * case_dt / dt))
        case_file = folder / "case.toml"
        case_file.write_bytes(tomli_w.dumps(variant).encode())
        resume_from = _last_snapshot_time(run)
        started = time.monotonic()
        code = run_case(case_file, run, resume=resume_from is not None)
        timing.append({"from_s": resume_from or 0.0, "to_s": max(_covered_end(run), 0.0),
                       "wall_s": time.monotonic() - started, "threads": _fluid_threads()})
        timing_file.write_text(json.dumps(timing) + "\n")
    summary = {"setting": label, "adaptive": adaptive, "dt": dt, "end": end, "exit": code,
               "wall_s": sum(t["wall_s"] for t in timing) if timing else float("nan"),
               "timed_s": sum(t["to_s"] - t["from_s"] for t in timing), "resumed": len(timing) > 1,
               "threads": sorted({t.get("threads", 0) for t in timing})}
    done.write_text(json.dumps(summary) + "\n")
    return summary


def gauge_x(case: dict, name: str) -> float | None:
    for probe in case.get("probes", []):
        if probe.get("name") == name and probe.get("type") == "level":
            return float(probe["x"])
    return None


def analyse_run(case: dict, run: Path, gauge: str = DEFAULT_GAUGE, pair: tuple[str, str] = DEFAULT_PAIR,
                t_max: float = math.inf) -> dict:
    """The figures of one run's fluid.h5 up to t_max (NaN where the record is too short or a gauge is missing)."""
    nan = float("nan")
    row = {"particles": 0, "steps": 0, "simulated_s": 0.0, "height_m": nan, "height_error_pct": nan,
           "phase_error_deg": nan, "second_harmonic_m": nan, "period_s": nan, "reflection": nan,
           "incident_height_m": nan, "periods": 0}
    try:
        steps, probes = read_fluid(run / "fluid.h5")
    except UNREADABLE:
        return row
    steps = steps[steps[:, 0] <= t_max + 1e-9]
    probes = {name: p[p[:, 0] <= t_max + 1e-9] for name, p in probes.items()}
    if len(steps) == 0:
        return row
    row.update(particles=int(steps[0, 5]), steps=len(steps), simulated_s=float(steps[-1, 0]))
    wave = wave_from_case(case)
    x = gauge_x(case, gauge)
    if wave is None or x is None or gauge not in probes:
        return row
    series = probes[gauge]
    t_end = float(series[-1, 0]) if len(series) else 0.0
    t0, t1, n = steady_window(t_end, wave, x)
    row["periods"] = n
    row["window"] = [t0, t1]
    if n >= 1:
        t, eta = series[:, 0], series[:, 1] - wave.depth
        fit = fit_harmonics(t, eta, wave.period, (t0, t1))
        row.update(height_m=fit.height, height_error_pct=100 * (fit.height - wave.height) / wave.height,
                   phase_error_deg=math.degrees(phase_error(fit, wave, x)), second_harmonic_m=fit.second_amplitude)
        row["period_s"], _ = phase_drift_period(t, eta, wave.period, (t0, t1))
    xs = [gauge_x(case, name) for name in pair]
    if all(v is not None for v in xs) and all(name in probes for name in pair):
        a, b = probes[pair[0]], probes[pair[1]]
        w0, w1, m = steady_window(min(float(a[-1, 0]), float(b[-1, 0])), wave, max(xs))
        if m >= 1:
            try:
                s = reflection_from_gauges(a[:, 0], a[:, 1] - wave.depth, xs[0], b[:, 0], b[:, 1] - wave.depth, xs[1],
                                           wave.period, wave.k, (w0, w1))
                row.update(reflection=s.reflection, incident_height_m=s.incident_height)
            except ValueError as e:
                say(f"study: {run}: {e}")
    return row


def benchmark_costs(output: Path) -> dict[tuple[str, str], dict]:
    """`./mpsfem bench waves`'s figures by (case, setting label), each at the most threads it measured; empty
    without its file."""
    try:
        runs = json.loads((output / COST_FILE).read_text())["runs"]
    except (OSError, KeyError, ValueError):
        return {}
    costs: dict[tuple[str, str], dict] = {}
    for r in runs:
        key = (r["case"], r["setting"])
        if math.isfinite(r["wall_per_simulated_s"]) and r["threads"] >= costs.get(key, {"threads": -1})["threads"]:
            costs[key] = r
    return costs


def _row(folder: Path, gauge: str, pair: tuple[str, str], costs: dict[tuple[str, str], dict],
         end: float | None = None) -> dict:
    """The table row of one study run: folder holds its case variant (case.toml), done.json and run/. The record
    is analysed up to end (default: the end the run was last asked for); costs: benchmark_costs()."""
    summary = json.loads((folder / "done.json").read_text())
    with open(folder / "case.toml", "rb") as f:
        case = tomllib.load(f)
    case_end = float(end if end is not None else case["time"]["end"])
    row = {"case": folder.name.removesuffix(f"-{summary['setting']}"), "spacing_m": float(case["fluid"]["spacing"]),
           "dt_setting": summary["setting"], "adaptive": summary["adaptive"], "exit": summary["exit"],
           "wall_s": summary["wall_s"], "threads": _threads_label(summary.get("threads", [0]))}
    row.update(analyse_run(case, folder / "run", gauge, pair, t_max=case_end))
    row["target_height_m"] = float(case["wavemaker"]["height"]) if "wavemaker" in case else float("nan")
    timed = summary.get("timed_s", 0.0)
    row["wall_per_simulated_s"] = row["wall_s"] / timed if timed > 0 else float("nan")
    row["completed"] = summary["exit"] == 0 and row["simulated_s"] >= case_end - 0.5 * summary["dt"]
    bench = costs.get((row["case"], row["dt_setting"]), {})
    row["bench_wall_per_simulated_s"] = bench.get("wall_per_simulated_s", float("nan"))
    row["bench_threads"] = bench.get("threads", 0)
    return row


def _threads_label(counts: list[int]) -> str:
    """'2', or '1+2' for a run whose pieces ran on different thread counts; '?' for a piece timed before the
    study recorded them (0)."""
    return "+".join("?" if n == 0 else str(n) for n in counts)


def _fmt(v, spec: str) -> str:
    return "" if isinstance(v, float) and not math.isfinite(v) else format(v, spec)


COLUMNS = ["case", "spacing_m", "dt_setting", "particles", "steps", "simulated_s", "wall_s", "threads", "wall_per_simulated_s",
           "bench_wall_per_simulated_s", "bench_threads",
           "height_m", "target_height_m", "height_error_pct", "phase_error_deg", "second_harmonic_m", "period_s",
           "reflection", "incident_height_m", "periods", "completed"]


def _table(rows: list[dict], gauge: str, pair: tuple[str, str]) -> str:
    lines = [
        "# Wave study",
        "",
        f"Height and phase at {gauge}: first harmonic fitted over the steady window (the latest whole periods, from",
        "the fully faded-in wave plus half a period); error against the wavemaker's target height H (Biesel's stroke),",
        "phase error = measured minus linear-theory phase lag k x (positive: the wave arrives late). Period: from the",
        "drift of the first harmonic's phase, fitted period by period over the window. Reflection: two-gauge",
        f"separation (Goda & Suzuki 1976) from {pair[0]} and {pair[1]}.",
        "particles: fluid particles at t = 0. No filtering of the gauge records. wall s per simulated s: the run's",
        "own (its timed pieces, on the threads given); benchmark: `./mpsfem bench waves`, every setting resumed from",
        "one state per spacing on one machine, back to back (threads in brackets), the figure to compare settings by.",
        "",
        "| case | spacing [m] | dt | particles | steps | threads | wall s per simulated s | benchmark | height [m] "
        "| error vs H [%] | phase error [deg] | period [s] | reflection | periods | completed |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['case']} | {r['spacing_m']:g} | {r['dt_setting']} | {r['particles']} | {r['steps']} | {r['threads']} "
            f"| {_fmt(r['wall_per_simulated_s'], '.1f')} | {_bench_cell(r)} | {_fmt(r['height_m'], '.4f')} | {_fmt(r['height_error_pct'], '+.1f')} "
            f"| {_fmt(r['phase_error_deg'], '+.1f')} | {_fmt(r['period_s'], '.4f')} | {_fmt(r['reflection'], '.3f')} "
            f"| {r['periods']} | {'yes' if r['completed'] else 'no (exit ' + str(r['exit']) + ')'} |"
        )
    return "\n".join(lines) + "\n"


def _bench_cell(row: dict) -> str:
    cost = row["bench_wall_per_simulated_s"]
    return f"{cost:.1f} ({row['bench_threads']})" if math.isfinite(cost) else ""


def _csv(rows: list[dict], file: Path, gauge: str, pair: tuple[str, str]) -> None:
    with open(file, "w", newline="") as f:
        f.write(f"# wave study: height/phase/period at {gauge}, reflection from {pair[0]} and {pair[1]}; "
                "gauge records not filtered\n")
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def _plot(rows: list[dict], file: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    markers = {False: "o", True: "s"}
    plotted = False
    # The benchmark's costs where it measured every row (one machine, one state), the runs' own otherwise.
    benchmarked = all(math.isfinite(r["bench_wall_per_simulated_s"]) for r in rows)
    cost_key = "bench_wall_per_simulated_s" if benchmarked and rows else "wall_per_simulated_s"
    cost_label = ("wall time per simulated second [s], ./mpsfem bench waves" if cost_key.startswith("bench")
                  else "wall time per simulated second [s], the runs' own")
    for r in rows:
        cost = r[cost_key]
        if not math.isfinite(cost) or not math.isfinite(r["height_error_pct"]):
            continue
        plotted = True
        label = f"l0 = {r['spacing_m']:g}, {r['dt_setting']}" + ("" if r["completed"] else " (stopped)")
        for ax, key in zip(axes, ("height_error_pct", "phase_error_deg")):
            ax.plot(cost, r[key], markers[r["adaptive"]], label=label, fillstyle="full" if r["completed"] else "none")
    axes[0].set(xlabel=cost_label, ylabel="height error vs H [%]", title="wave height")
    axes[1].set(xlabel=cost_label, ylabel="phase error [deg]", title="phase (+: late)")
    for ax in axes:
        ax.axhline(0, color="k", lw=0.5)
        ax.grid(True, alpha=0.3)
        if plotted:
            ax.set_xscale("log")
    if plotted:
        # Beside the panels, not in one: a point can sit anywhere in them.
        axes[1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    fig.savefig(file, dpi=120, bbox_inches="tight")
    plt.close(fig)


def wave_study(cases: list[Path] | None, dt_settings: list[str], end: float | None, output: Path | None,
               gauge: str = DEFAULT_GAUGE, pair: tuple[str, str] = DEFAULT_PAIR) -> int:
    cases = [c.resolve() for c in cases] if cases else [ROOT / c for c in DEFAULT_CASES]
    output = output or ROOT / "runs" / "study-waves"
    output.mkdir(parents=True, exist_ok=True)
    requested: dict[Path, float] = {}
    interrupted = False
    for case_file in cases:
        with open(case_file, "rb") as f:
            case = tomllib.load(f)
        case_end = float(end if end is not None else case["time"]["end"])
        for setting in dt_settings:
            label = parse_dt(setting, float(case["time"]["dt"]))[0]
            folder = output / f"{case_file.stem}-{label}"
            say(f"study: {case_file.name}, {label}, to t = {case_end:g} s")
            requested[folder] = case_end
            # Stopped from outside (Ctrl-C, SIGTERM, a session's end): the rest waits for the next invocation.
            interrupted = _run_one(case, setting, case_end, folder)["exit"] == INTERRUPTED
            if interrupted:
                break
        if interrupted:
            break
    # The table covers every run in the study folder, so a study can grow over several invocations (one spacing
    # or time step at a time) and still come out as one table; this invocation's runs are cut at its end.
    folders = sorted(done.parent for done in output.glob("*/done.json"))
    costs = benchmark_costs(output)
    rows = [_row(folder, gauge, pair, costs, requested.get(folder)) for folder in folders]
    finished = all(row["completed"] for folder, row in zip(folders, rows) if folder in requested)
    rows.sort(key=lambda r: (-r["spacing_m"], r["dt_setting"]))
    table = _table(rows, gauge, pair)
    (output / "wave_study.md").write_text(table)
    _csv(rows, output / "wave_study.csv", gauge, pair)
    _plot(rows, output / "wave_study.png")
    print(table)
    say(f"study: table and plot in {output}")
    if interrupted:
        say("study: interrupted; the same command goes on from the runs' last snapshots")
        return INTERRUPTED
    return 0 if finished else 1
