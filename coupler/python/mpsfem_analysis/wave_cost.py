"""`./mpsfem bench waves`: the cost of each time-step setting of a wave study, measured back to back on one
machine from one state per spacing.

The study's own wall times come from runs made over several sessions, on machines that ran the same step up
to 1.5 times slower from one day to the next, some with other work beside them; they say what a run took, not
what one setting costs against another. This benchmark takes, for every case of the study, the snapshot
nearest --at among that case's runs (so each spacing's settings all start from the same particles), and
resumes from it, for every time-step setting found in the study and every thread count asked, for --span
simulated seconds, one run after the other. The state it starts from is kept in STUDY/states/<case>/ (`pack`
carries it; git does not: .gitignore), so the benchmark can be run again on the same particles after the runs' own
snapshots are gone (a finished run's pack keeps none). Where a case has no state at all, neither kept nor in its
runs, the benchmark makes one: it runs the case, with the setting of its cheapest run, from t = 0 to --at and keeps
the last snapshot in STUDY/states/<case>/; that costs what the study's runs took per simulated second times --at
(printed before it starts). A study folder with no runs left but kept states of the study's default cases is
benchmarked on those cases as their files say, with the study's default time-step settings. It prints, per run,
the steps, ms per step, mean PPE iterations and wall seconds per simulated second (the whole process: start-up,
reading the snapshot and writing its output included; with a span of 0.1 s the start-up is a few per cent of the
shortest run), the fluid's peak memory (as it reports it) and the mean ms of each phase of a step, and writes them to
STUDY/wave_cost.json, from which `./mpsfem study waves` adds them to its table and plot.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import json
import math
import os
import re
import shutil
import time
import tomllib
from pathlib import Path

import numpy as np
import tomli_w

from mpsfem_launch.restart_point import complete_snapshots
from mpsfem_launch.run import INTERRUPTED, run_case, say
from mpsfem_launch.scene import ROOT
from mpsfem_protocol import SECONDS_PER_TICK

from .pack import STATES
from .wave_study import COST_FILE, DEFAULT_CASES, DEFAULT_DT, UNREADABLE, parse_dt, read_fluid, setting_variant

def _study_runs(study: Path) -> dict[str, list[tuple[Path, dict, dict]]]:
    """The study's runs by case: (folder, done.json, case variant) for every folder with both."""
    runs: dict[str, list[tuple[Path, dict, dict]]] = {}
    for done_file in sorted(study.glob("*/done.json")):
        folder = done_file.parent
        summary = json.loads(done_file.read_text())
        with open(folder / "case.toml", "rb") as f:
            case = tomllib.load(f)
        runs.setdefault(folder.name.removesuffix(f"-{summary['setting']}"), []).append((folder, summary, case))
    return runs


def _cheapest_run(runs: list[tuple[Path, dict, dict]]) -> tuple[Path, dict, dict]:
    """The run with the least wall time per simulated second (its case variant makes a missing state)."""
    def cost(run):
        summary = run[1]
        return summary["wall_s"] / summary["timed_s"] if summary.get("timed_s", 0) > 0 else math.inf
    return min(runs, key=cost)


def _make_state(kept: Path, runs: list[tuple[Path, dict, dict]], at: float) -> Path | None | int:
    """Runs the case from t = 0 to `at` with its cheapest run's setting and keeps the last snapshot in kept/snapshots;
    the snapshot's path, None when the run failed, INTERRUPTED when it was interrupted."""
    folder, summary, case = _cheapest_run(runs)
    per_simulated_s = summary["wall_s"] / summary["timed_s"] if summary.get("timed_s", 0) > 0 else math.nan
    say(f"bench waves: {kept.name}: no state kept and no snapshot in its runs: making one, running it with "
        f"{summary['setting']} from t = 0 to {at:g} s (expected about {per_simulated_s * at / 60:.0f} min of wall time "
        f"at {folder.name}'s {per_simulated_s:.0f} s per simulated second); kept in {kept / 'snapshots'}")
    work = kept / "making"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    variant = setting_variant(case, f"{kept.name}-state", bool(summary["adaptive"]), float(summary["dt"]), at)
    variant["fluid"]["output_every"] = 10**9  # no snapshot but the last step's
    case_file = work / "case.toml"
    case_file.write_bytes(tomli_w.dumps(variant).encode())
    code = run_case(case_file, work / "run")
    if code == INTERRUPTED:
        return INTERRUPTED
    made = complete_snapshots(work / "run")
    if code != 0 or not made:
        say(f"bench waves: {kept.name}: the run to t = {at:g} s failed (exit {code}); its output is in {work}")
        return None
    (kept / "snapshots").mkdir(parents=True, exist_ok=True)
    snapshot = made[max(made)]
    state = Path(shutil.move(snapshot, kept / "snapshots" / snapshot.name))
    shutil.rmtree(work)
    return state


def _nearest_state(kept: Path, runs: list[tuple[Path, dict, dict]], at: float) -> tuple[Path, float, dict] | None:
    """(snapshot file, its time, a case variant of the case) nearest to `at` over the states kept in `kept` and the
    runs' snapshots; a run's snapshot that is taken is copied into `kept` first. The variant is the first run's:
    the variants of one case differ only in what each measured run sets anew."""
    candidates = [(path, ticks) for ticks, path in complete_snapshots(kept).items()]
    candidates += [(path, ticks) for folder, _, _ in runs for ticks, path in complete_snapshots(folder / "run").items()]
    if not candidates:
        return None
    path, ticks = min(candidates, key=lambda c: abs(c[1] * SECONDS_PER_TICK - at))
    if path.parent != kept / "snapshots":
        (kept / "snapshots").mkdir(parents=True, exist_ok=True)
        path = Path(shutil.copyfile(path, kept / "snapshots" / path.name))
    return path, ticks * SECONDS_PER_TICK, runs[0][2]


def _settings(runs: dict[str, list[tuple[Path, dict, dict]]]) -> list[tuple[str, bool, float]]:
    """Every (label, adaptive, dt) found in the study, each once, in the order first seen."""
    found = {}
    for case_runs in runs.values():
        for _, summary, _ in case_runs:
            found.setdefault(summary["setting"], (summary["setting"], bool(summary["adaptive"]), float(summary["dt"])))
    return list(found.values())


PHASES = ("neighbours", "assembly", "ppe_setup", "ppe_solve", "rest")  # the fluid's steps columns 7-11, in ms


def _measure(case_name: str, case: dict, snapshot: Path, t0: float, setting: tuple[str, bool, float], span: float,
             threads: int, folder: Path) -> dict:
    """One timed resumption from the snapshot; folder is made and removed."""
    label, adaptive, dt = setting
    shutil.rmtree(folder, ignore_errors=True)
    (folder / "run" / "snapshots").mkdir(parents=True)
    shutil.copyfile(snapshot, folder / "run" / "snapshots" / snapshot.name)
    variant = setting_variant(case, folder.name, adaptive, dt, t0 + span)
    variant["fluid"]["output_every"] = 10**9  # no snapshot but the last step's
    case_file = folder / "case.toml"
    case_file.write_bytes(tomli_w.dumps(variant).encode())
    previous = os.environ.get("OMP_NUM_THREADS")
    os.environ["OMP_NUM_THREADS"] = str(threads)
    try:
        started = time.monotonic()
        code = run_case(case_file, folder / "run", resume=True)
        wall = time.monotonic() - started
    finally:
        if previous is None:
            os.environ.pop("OMP_NUM_THREADS")
        else:
            os.environ["OMP_NUM_THREADS"] = previous
    row = {"case": case_name, "spacing": float(case["fluid"]["spacing"]), "setting": label, "threads": threads,
           "from_s": t0, "span_s": span,
           "exit": code, "wall_s": wall, "steps": 0, "ms_per_step": math.nan, "ppe_iterations": math.nan,
           "wall_per_simulated_s": math.nan}
    try:
        steps, _ = read_fluid(folder / "run" / "fluid.h5")
    except UNREADABLE:
        steps = np.zeros((0, 3))
    steps = steps[steps[:, 0] > t0 + 1e-9]
    if code == 0 and len(steps):
        covered = float(steps[-1, 0]) - t0
        row.update(steps=len(steps), ms_per_step=1e3 * wall / len(steps), ppe_iterations=float(steps[:, 2].mean()),
                   wall_per_simulated_s=wall / covered,
                   particles=int(steps[-1, 5]) if steps.shape[1] > 5 else None)  # fluid particles at the end
        if steps.shape[1] >= 12:  # the phases' means over the steps, in ms (the fluid's `steps_columns`)
            row["phases_ms"] = dict(zip(PHASES, (float(x) for x in steps[:, 7:12].mean(axis=0))))
    row["peak_mb"], row["bytes_per_particle"] = _peak_memory(folder / "run" / "logs" / "fluid.log")
    shutil.rmtree(folder, ignore_errors=True)
    return row


def _peak_memory(log: Path) -> tuple[float, float]:
    """(MB, bytes per particle) of the fluid's peak resident memory, from the line it prints at its end; NaN without."""
    try:
        for line in reversed(log.read_text().splitlines()):
            m = re.search(r"peak memory ([0-9.]+) MB, ([0-9.]+) bytes per particle", line)
            if m:
                return float(m.group(1)), float(m.group(2))
    except OSError:
        pass
    return math.nan, math.nan


def _phases(row: dict) -> str:
    return " / ".join(f"{row['phases_ms'][p]:.1f}" for p in PHASES) if "phases_ms" in row else "-"


def _table(rows: list[dict]) -> str:
    lines = ["| case | dt | threads | from [s] | steps | ms per step | PPE iterations | wall s per simulated s "
             "| against the case's cheapest | peak memory [MB] | bytes per particle "
             "| ms: neighbours / assembly / PPE set-up / solve / rest |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    cheapest = {}
    for r in rows:
        key = (r["case"], r["threads"])
        if math.isfinite(r["wall_per_simulated_s"]):
            cheapest[key] = min(cheapest.get(key, math.inf), r["wall_per_simulated_s"])
    for r in rows:
        ratio = r["wall_per_simulated_s"] / cheapest.get((r["case"], r["threads"]), math.nan)
        lines.append(f"| {r['case']} | {r['setting']} | {r['threads']} | {r['from_s']:.2f} | {r['steps']} "
                     f"| {r['ms_per_step']:.1f} | {r['ppe_iterations']:.1f} | {r['wall_per_simulated_s']:.1f} "
                     f"| {ratio:.2f} | {r.get('peak_mb', math.nan):.0f} | {r.get('bytes_per_particle', math.nan):.0f} "
                     f"| {_phases(r)} |")
    return "\n".join(lines) + "\n"


CSV_COLUMNS = ("spacing", "dt_setting", "particles", "threads", "ms_per_step", "wall_s_per_sim_s", "ppe_iterations",
               "date")


def _write_csv(rows: list[dict], file: Path) -> None:
    file.parent.mkdir(parents=True, exist_ok=True)
    today = datetime.date.today().isoformat()
    with open(file, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(CSV_COLUMNS)
        for r in rows:
            writer.writerow([f"{r['spacing']:g}", r["setting"], "" if r.get("particles") is None else r["particles"],
                             r["threads"], f"{r['ms_per_step']:.1f}", f"{r['wall_per_simulated_s']:.1f}",
                             f"{r['ppe_iterations']:.2f}", today])


def _kept_states_only(study: Path) -> tuple[dict[str, list[tuple[Path, dict, dict]]], list[tuple[str, bool, float]]]:
    """Where the study has no runs left but kept states of its default cases: those cases as the case files say,
    with the study's default time-step settings (so the benchmark needs no study to be run first)."""
    runs = {}
    for case_file in DEFAULT_CASES:
        name = Path(case_file).stem
        if complete_snapshots(study / STATES / name):
            with open(ROOT / case_file, "rb") as f:
                runs[name] = [(ROOT / case_file, {}, tomllib.load(f))]
    # The default settings name their steps ("2e-4", "adaptive:0.001"): no case's own dt is needed to read them.
    return runs, [parse_dt(s, math.nan) for s in DEFAULT_DT]


def wave_cost(study: Path, at: float, span: float, threads: list[int], csv_file: Path | None = None) -> int:
    runs = _study_runs(study)
    settings = _settings(runs)
    if not runs:
        runs, settings = _kept_states_only(study)
    if not runs:
        say(f"bench waves: {study}: no study runs there (folders with done.json and case.toml) and no kept states of "
            f"its cases ({STATES}/<case>/snapshots)")
        return 2
    rows = []
    for case_name, case_runs in runs.items():
        kept = study / STATES / case_name
        state = _nearest_state(kept, case_runs, at)
        if state is None:
            made = _make_state(kept, case_runs, at)
            if made == INTERRUPTED:
                say("bench waves: interrupted; nothing written")
                return INTERRUPTED
            if made is None:
                continue
            state = _nearest_state(kept, case_runs, at)
        snapshot, t0, case = state
        for setting in settings:
            for n in threads:
                say(f"bench waves: {case_name}, {setting[0]}, {n} thread(s), from t = {t0:g} s for {span:g} s")
                row = _measure(case_name, case, snapshot, t0, setting, span, n, study / "bench" / f"{case_name}-{setting[0]}-t{n}")
                if row["exit"] == INTERRUPTED:
                    say("bench waves: interrupted; nothing written")
                    return INTERRUPTED
                rows.append(row)
    shutil.rmtree(study / "bench", ignore_errors=True)
    (study / COST_FILE).write_text(json.dumps({"at_s": at, "span_s": span, "threads": threads, "runs": rows}, indent=1) + "\n")
    csv_file = csv_file or study / "waves.csv"
    _write_csv(rows, csv_file)
    print(_table(rows))
    say(f"bench waves: figures in {study / COST_FILE} and {csv_file}")
    return 0 if all(r["exit"] == 0 for r in rows) else 1


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="mpsfem bench waves", description=__doc__.split("\n\n")[0])
    parser.add_argument("--study", type=Path, default=ROOT / "runs" / "study-waves", help="the wave study's folder")
    parser.add_argument("--at", type=float, default=11.0,
                        help="simulated time of the state to start from [s]: the study snapshot nearest it, per case; a "
                             "case with none is run from t = 0 to it first (its cost is printed; kept in STUDY/states/)")
    parser.add_argument("--span", type=float, default=0.1, help="simulated seconds per measured run")
    parser.add_argument("--threads", default="1,2", help="OpenMP thread counts, comma-separated")
    parser.add_argument("--csv", type=Path,
                        help="the table as CSV (default: docs/results/bench/waves.csv for the project's own study, "
                             "STUDY/waves.csv for any other)")
    args = parser.parse_args(argv)
    if not args.span > 0:
        parser.error("--span: must be positive")
    study = args.study.resolve()
    csv_file = args.csv or (ROOT / "docs" / "results" / "bench" / "waves.csv"
                            if study == (ROOT / "runs" / "study-waves").resolve() else None)
    return wave_cost(study, args.at, args.span, [int(n) for n in args.threads.split(",")], csv_file)
