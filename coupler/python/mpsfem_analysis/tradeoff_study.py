"""`./mpsfem study tradeoff`: the speed-accuracy map. For the paper's wave tank and for the elastic gate, each
setting's error against a fine reference run against its wall time, over the knobs a user turns (spacing, time
step, k, PPE tolerance, coupling tolerance), one knob at a time from a base setting; the Pareto front and three
recommended settings read off it.

- waves (`cases/wave_tank_dx0.015.toml`, to 9.6 s: two steady periods at 3.5 m): the first harmonic of the level at
  3.5 m, fitted over the common steady window; error = |C1 - C1_ref| / |C1_ref| in percent (C1 the complex amplitude,
  so a height error and a phase error both count), with the height's difference and the phase's beside it.
- gate (`cases/elastic_gate.toml`, to 0.2 s: the opening and its peak): the RMS over the reference's structure steps
  of the distance between the free end's displacement and the reference's, in mm.

A setting that did not reach the end has no error and is left out of the front (its outcome says why). Wall times
are comparable within one study run on one machine: each run's own wall time, on the threads recorded beside it.

Recommended (from the front, the reference left out): fast = the cheapest point; accurate = the point of least
error; balanced = the point of least error x wall time (the knee on the log-log plot).

Each run lives in OUTPUT/<target>/<setting>/ and is skipped once it finished (resumable); `--reference-run FOLDER`
adopts a run made earlier with the reference's setting (checked key by key) instead of running it again. Tables:
OUTPUT/tradeoff_<target>.csv, the plot OUTPUT/tradeoff_<target>.png, the recommendations OUTPUT/tradeoff.md.
"""

from __future__ import annotations

import csv
import json
import math
import os
import shutil
import textwrap
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from mpsfem_launch.overrides import apply_override
from mpsfem_launch.run import INTERRUPTED, say
from mpsfem_launch.scene import ROOT

from .compare_tip import end_history
from .engine import run_cases
from .stability_study import _fluid_reached, _reached_and_passes, classify
from .wave_analysis import fit_harmonics, steady_window, wave_from_case
from .wave_study import UNREADABLE, read_fluid

# The knobs, as the case keys they set, and their short names in the table.
KNOBS = {"spacing": "fluid.spacing", "dt": "time.dt", "adaptive": "fluid.adaptive_time_step", "k": "coupling.substeps",
         "ppe_tolerance": "fluid.ppe.tolerance", "coupling_tolerance": "coupling.implicit.tolerance"}


@dataclass(frozen=True)
class Setting:
    changes: tuple[tuple[str, object], ...]  # (knob, value) from the base case
    reference: bool = False

    @property
    def name(self) -> str:
        if not self.changes:
            return "reference-case" if self.reference else "case"
        text = "-".join(f"{knob}{value if isinstance(value, bool) else f'{value:g}'}" for knob, value in self.changes)
        return ("reference-" if self.reference else "") + text.replace("True", "on").replace("False", "off")


@dataclass(frozen=True)
class Target:
    label: str
    case: Path
    end: float
    unit: str  # of the error
    base: str  # the setting the knobs are turned from
    settings: tuple[Setting, ...] = field(default_factory=tuple)


def S(*changes, reference=False) -> Setting:
    return Setting(tuple(changes), reference)


# The wave tank's reference is the case as shipped (0.015 m, Courant-limited, 25 min to 9.6 s on one thread); its
# knobs are turned at 0.025 m (a few minutes a run). A finer reference (0.01 m, 80 min a run here) did not fit: the
# wave study measured the reference's own distance from 0.0075 m as 1.5 points of height and 6 degrees of phase
# (docs/results/README.md, wave study), so errors below about 6% here are below what the reference itself resolves.
WAVES = Target("waves", ROOT / "cases" / "wave_tank_dx0.015.toml", 9.6, "%", "spacing0.025", (
    S(reference=True),
    S(("spacing", 0.03)),
    S(("spacing", 0.025)),
    S(("spacing", 0.02)),
    S(("spacing", 0.025), ("dt", 2e-3)),
    S(("spacing", 0.025), ("adaptive", False), ("dt", 5e-4)),
    S(("spacing", 0.025), ("ppe_tolerance", 1e-4)),
    S(("spacing", 0.025), ("ppe_tolerance", 1e-8)),
))

# The gate's reference halves the spacing and tightens the coupling tenfold; the knobs are turned from the case.
GATE = Target("gate", ROOT / "cases" / "elastic_gate.toml", 0.2, "mm", "case", (
    S(("spacing", 0.00125), ("coupling_tolerance", 1e-5), reference=True),
    S(),
    S(("spacing", 0.003)),  # coarser than 0.0033 m the 0.005 m gate is one particle layer, which water passes
    S(("spacing", 0.002)),
    S(("k", 2)),
    S(("k", 20)),
    S(("dt", 1e-4)),
    S(("dt", 2.5e-5)),
    S(("ppe_tolerance", 1e-6)),
    S(("coupling_tolerance", 1e-3)),
    S(("coupling_tolerance", 1e-5)),
))

TARGETS = {t.label: t for t in (WAVES, GATE)}
COLUMNS = ("name", "spacing", "dt", "adaptive", "k", "ppe_tolerance", "coupling_tolerance", "reference", "outcome",
           "wall_s", "threads", "error", "error_unit", "height_diff_pct", "phase_diff_deg", "peak_mm", "pareto")


def _get(case: dict, key: str):
    node = case
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def setting_case(base: dict, setting: Setting, end: float) -> dict:
    case = json.loads(json.dumps(base))  # deep copy
    case["time"]["end"] = end
    case["fluid"]["output_every"] = 10**9  # the error needs the records only
    for knob, value in setting.changes:
        apply_override(case, f"{KNOBS[knob]}={json.dumps(value)}")  # as `--set` does (json's true, 1e-05 are TOML)
    return case


def _comparable(case: dict) -> dict:
    """A case without what a reference run may differ in: its name, its end, its snapshot interval."""
    out = json.loads(json.dumps(case))
    out.get("run", {}).pop("name", None)
    out.get("run", {}).pop("output", None)
    out["time"].pop("end", None)
    out["fluid"].pop("output_every", None)
    return out


def _differences(a, b, prefix="") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for key in sorted(set(a) | set(b)) for d in _differences(a.get(key), b.get(key), f"{prefix}{key}.")]
    return [] if a == b else [f"{prefix.rstrip('.')} ({a!r} against {b!r})"]


def adopt_reference(run: Path, folder: Path, wanted: dict, end: float) -> None:
    """Takes an earlier run made with the reference's setting as the study's reference (its records, not its
    snapshots); a SystemExit names every key that differs, or says that it ends too early."""
    with open(run / "case.toml", "rb") as f:
        theirs = tomllib.load(f)
    differ = _differences(_comparable(theirs), _comparable(wanted))
    if differ:
        raise SystemExit(f"study tradeoff: --reference-run {run}: its case.toml differs from the reference setting in "
                         + "; ".join(differ))
    if float(theirs["time"]["end"]) < end - 1e-9:
        raise SystemExit(f"study tradeoff: --reference-run {run}: it ends at {theirs['time']['end']} s, before the "
                         f"study's {end:g} s")
    (folder / "run").mkdir(parents=True, exist_ok=True)
    for name in ("case.toml", "fluid.h5", "interface.h5"):
        if (run / name).exists():
            shutil.copy2(run / name, folder / "run" / name)
    (folder / "case.toml").write_text((run / "case.toml").read_text())
    (folder / "done.json").write_text(json.dumps({"exit": 0, "wall_s": math.nan, "adopted_from": str(run)}) + "\n")


# The errors.

def _level_fit(case: dict, run: Path, end: float, gauge: str = "gauge_3.5"):
    """The first-harmonic fit at the gauge over the study's steady window; None without a long enough record."""
    wave = wave_from_case(case)
    x = next(float(p["x"]) for p in case["probes"] if p["name"] == gauge)
    try:
        _, probes = read_fluid(run / "fluid.h5")
    except UNREADABLE:
        return None
    series = probes.get(gauge)
    if series is None or len(series) == 0 or series[-1, 0] < end - 1e-6:
        return None
    t0, t1, n = steady_window(end, wave, x)
    if n < 1:
        raise SystemExit(f"study tradeoff: the end {end:g} s leaves no whole steady period at {gauge}")
    return fit_harmonics(series[:, 0], series[:, 1] - wave.depth, wave.period, (t0, t1))


def wave_errors(case: dict, run: Path, reference: Path, end: float) -> dict:
    fit, ref = _level_fit(case, run, end), _level_fit(case, reference, end)
    if fit is None or ref is None:
        return {}
    phase = math.degrees(math.remainder(fit.phase - ref.phase, 2 * math.pi))
    return {"error": 100 * abs(fit.complex_amplitude - ref.complex_amplitude) / abs(ref.complex_amplitude),
            "height_diff_pct": 100 * (fit.height - ref.height) / ref.height, "phase_diff_deg": phase}


def _tip(run: Path) -> np.ndarray | None:
    try:
        t, x, y, _ = end_history(run, 0)
    except (OSError, KeyError):
        return None
    return np.column_stack([t, x, y])


def tip_rms(tip: np.ndarray, reference: np.ndarray) -> float:
    """RMS over the reference's times of the distance between the two tips [m] (tip interpolated linearly)."""
    dx = np.interp(reference[:, 0], tip[:, 0], tip[:, 1]) - reference[:, 1]
    dy = np.interp(reference[:, 0], tip[:, 0], tip[:, 2]) - reference[:, 2]
    return float(np.sqrt(np.mean(dx**2 + dy**2)))


def gate_errors(case: dict, run: Path, reference: Path, end: float) -> dict:
    tip, ref = _tip(run), _tip(reference)
    if tip is None or ref is None or tip[-1, 0] < end - 1e-6 or ref[-1, 0] < end - 1e-6:
        return {}
    ref = ref[ref[:, 0] <= end + 1e-9]
    return {"error": 1e3 * tip_rms(tip, ref), "peak_mm": 1e3 * float(np.max(np.hypot(tip[:, 1], tip[:, 2])))}


ERRORS = {"waves": wave_errors, "gate": gate_errors}


# The front and the recommendations.

def pareto(points: list[tuple[float, float]]) -> list[bool]:
    """Which (cost, error) points no other point beats in both (ties kept)."""
    return [not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for c2, e2 in points) for c, e in points]


TOLERANCES = {"ppe_tolerance", "coupling_tolerance"}


def noise(target: Target, errors: dict[str, float]) -> float:
    """The spread (largest minus smallest) of the errors of the base setting and of the settings that change only a
    tolerance from it: what the runs' own scatter is, below which two settings' errors do not differ (NaN with
    fewer than two of them measured)."""
    named = [s for s in target.settings if s.name == target.base]
    if not named:
        return math.nan
    base = dict(named[0].changes)
    alike = [s.name for s in target.settings if not s.reference
             and {k for k, v in s.changes if base.get(k) != v} <= TOLERANCES and set(base) <= dict(s.changes).keys()]
    measured = [errors[name] for name in alike if name in errors]
    return max(measured) - min(measured) if len(measured) >= 2 else math.nan


def recommend(rows: list[dict], scatter: float) -> dict[str, dict]:
    """fast, balanced and accurate from the front's rows (each with float 'wall_s' and 'error'): the cheapest, the
    cheapest whose error is within the scatter of the least (the least error itself where the scatter is unknown),
    and the least error."""
    front = [r for r in rows if r["pareto"]]
    if not front:
        return {}
    least = min(r["error"] for r in front)
    within = [r for r in front if r["error"] <= least + (0.0 if math.isnan(scatter) else scatter)]
    return {"fast": min(front, key=lambda r: r["wall_s"]), "balanced": min(within, key=lambda r: r["wall_s"]),
            "accurate": min(front, key=lambda r: r["error"])}


def _row(target: Target, setting: Setting, case: dict, folder: Path, reference: Path) -> dict:
    summary = json.loads((folder / "done.json").read_text())
    row = {"name": setting.name, "reference": setting.reference, "wall_s": float(summary.get("wall_s", math.nan)),
           "threads": summary.get("threads", ""), "error_unit": target.unit, "pareto": False}
    for knob, key in KNOBS.items():
        value = _get(case, key)
        row[knob] = "" if value is None else value
    figures = ERRORS[target.label](case, folder / "run", reference, target.end)
    if setting.reference:  # its own figures (the gate's peak), not its zero distance from itself
        figures = {k: v for k, v in figures.items() if k == "peak_mm"}
    row.update(figures)
    if setting.reference:
        row["outcome"] = "reference"
    elif "error" in figures:
        row["outcome"] = "reached the end"
    else:
        log = folder / "launcher.log"
        run = folder / "run"
        reached = _reached_and_passes(run)[0] if (run / "interface.h5").exists() else _fluid_reached(run)
        outcome, _, detail = classify(summary.get("exit", 1), log.read_text(errors="replace") if log.exists() else "",
                                      reached, target.end)
        detail = " ".join(detail.replace(f"{folder}/", "").split())[:300]
        row["outcome"] = f"{outcome}: {detail}" if detail else outcome
    return row


def _plot(target: Target, rows: list[dict], best: dict[str, dict], scatter: float, file: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter

    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    measured = [r for r in rows if "error" in r and math.isfinite(r["wall_s"])]
    for r in measured:
        ax.scatter(r["wall_s"], r["error"], s=50, c="tab:blue" if r["pareto"] else "0.6", edgecolors="k", zorder=3)
        ax.annotate(r["name"], (r["wall_s"], r["error"]), fontsize=7, xytext=(5, 3), textcoords="offset points")
    front = sorted((r for r in measured if r["pareto"]), key=lambda r: r["wall_s"])
    ax.plot([r["wall_s"] for r in front], [r["error"] for r in front], "-", c="tab:blue", lw=1)
    if best and math.isfinite(scatter):
        least = best["accurate"]["error"]
        ax.axhspan(least, least + scatter, color="tab:blue", alpha=0.1, label="within the scatter of the least error")
    labels: dict[str, list[str]] = {}
    for label, r in best.items():
        labels.setdefault(r["name"], []).append(label)
    for r in measured:
        if r["name"] in labels:
            ax.annotate(", ".join(labels[r["name"]]), (r["wall_s"], r["error"]), fontsize=8, color="tab:red",
                        xytext=(-10, -14), textcoords="offset points", weight="bold")
    reference = next((r for r in rows if r["reference"] and math.isfinite(r["wall_s"])), None)
    if reference is not None:
        ax.axvline(reference["wall_s"], color="k", ls="--", lw=1, label=f"the reference run ({reference['name']})")
    what = {"waves": "first harmonic at 3.5 m: |C1 - C1_ref| / |C1_ref| [%]",
            "gate": "tip RMS against the reference [mm]"}[target.label]
    ax.set(xscale="log", yscale="log", xlabel="wall time of the run [s]", ylabel=what,
           title=f"{target.label}: error against wall time to {target.end:g} s (blue: Pareto front)")
    plain = FuncFormatter(lambda value, _: f"{value:g}")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(plain)
        axis.set_minor_formatter(plain)
    ax.tick_params(which="minor", labelsize=7)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def _write_table(rows: list[dict], file: Path) -> None:
    def cell(v):
        return f"{v:.4g}" if isinstance(v, float) and not isinstance(v, bool) else v

    with open(file, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        writer.writeheader()
        writer.writerows({k: cell(r.get(k, "")) for k in COLUMNS} for r in rows)


def _recommendations(results: dict[str, tuple[Target, list[dict], dict, float]]) -> str:
    lines = ["# Recommended settings (`./mpsfem study tradeoff`)", "",
             textwrap.fill("From each case's Pareto front (the reference left out): fast = the cheapest point; balanced "
                           "= the cheapest point whose error is within the scatter of the least; accurate = the least "
                           "error. The scatter is the spread of the errors of the base setting and of its "
                           "tolerance-only variants: errors closer than that do not tell two settings apart.", 116), ""]
    for target, rows, best, scatter in results.values():
        reference = next((r for r in rows if r["reference"]), None)
        ref_text = "none" if reference is None else (
            f"{reference['name']}, {reference['wall_s']:.0f} s" if math.isfinite(reference["wall_s"])
            else f"{reference['name']}, adopted")
        lines += [f"## {target.label} (`{target.case.relative_to(ROOT)}`, to {target.end:g} s; reference {ref_text})",
                  "", f"Scatter: {scatter:.3g} {target.unit} (base setting {target.base}).", "",
                  f"| choice | setting | error [{target.unit}] | wall s | threads |", "|---|---|---|---|---|"]
        for label in ("fast", "balanced", "accurate"):
            if label in best:
                r = best[label]
                lines.append(f"| {label} | {r['name']} | {r['error']:.3g} | {r['wall_s']:.0f} | {r['threads']} |")
        lines.append("")
    return "\n".join(lines)


def tradeoff_study(output: Path | None, targets: list[str], reference_runs: dict[str, Path] | None = None,
                   scheduler: str | None = None, workers: int = 1, only: list[str] | None = None,
                   end: float | None = None) -> int:
    """Runs and tabulates the targets' settings (only: those names and the reference; end: instead of each
    target's own end, for a quick look or a test). The targets' runs go together, so that a cluster stays busy."""
    output = output or ROOT / "runs" / "study-tradeoff"
    chosen = [_chosen(TARGETS[label], only, end, len(targets) == 1) for label in targets]
    cases, todo = {}, []
    for target in chosen:
        with open(target.case, "rb") as f:
            base = tomllib.load(f)
        cases[target.label] = {s: setting_case(base, s, target.end) for s in target.settings}
        reference = next(s for s in target.settings if s.reference)
        folder = output / target.label
        adopted = (reference_runs or {}).get(target.label)
        if adopted is not None and not (folder / reference.name / "done.json").exists():
            adopt_reference(adopted.resolve(), folder / reference.name, cases[target.label][reference], target.end)
        waiting = [(f"{target.label}/{s.name}", cases[target.label][s]) for s in target.settings
                   if not (folder / s.name / "done.json").exists()]
        say(f"study tradeoff {target.label}: {len(target.settings)} runs, {len(waiting)} to run, to t = "
            f"{target.end:g} s")
        todo += waiting
    todo.sort(key=lambda item: -_expected_cost(item[1]))  # the longest first, so that the workers finish together
    if run_cases("study tradeoff", todo, output, scheduler, workers) == INTERRUPTED:
        say("study tradeoff: interrupted; the same command runs the remaining ones")
        return INTERRUPTED
    threads = os.environ.get("OMP_NUM_THREADS", "")
    for name, _ in todo:
        done = output / name / "done.json"
        done.write_text(json.dumps({**json.loads(done.read_text()), "threads": threads}) + "\n")
    results = {}
    for target in chosen:
        results[target.label] = _tabulate(target, cases[target.label], output)
    (output / "tradeoff.md").write_text(_recommendations(results) + "\n")
    say(f"study tradeoff: tables, plots and tradeoff.md in {output}")
    return 0


def _chosen(target: Target, only: list[str] | None, end: float | None, alone: bool) -> Target:
    if only is not None:
        unknown = set(only) - {s.name for s in target.settings}
        if unknown and alone:
            raise SystemExit(f"study tradeoff: --settings: {', '.join(sorted(unknown))} not among {target.label}'s "
                             + ", ".join(s.name for s in target.settings))
        target = replace(target, settings=tuple(s for s in target.settings if s.reference or s.name in only))
    return target if end is None else replace(target, end=end)


def _tabulate(target: Target, cases: dict[Setting, dict], output: Path) -> tuple[Target, list[dict], dict, float]:
    folder = output / target.label
    reference = next(s for s in target.settings if s.reference)
    rows = [_row(target, s, cases[s], folder / s.name, folder / reference.name / "run") for s in target.settings]
    measured = [r for r in rows if not r["reference"] and "error" in r and math.isfinite(r["wall_s"])]
    for r, on_front in zip(measured, pareto([(r["wall_s"], r["error"]) for r in measured])):
        r["pareto"] = on_front
    scatter = noise(target, {r["name"]: r["error"] for r in measured})
    best = recommend(measured, scatter)
    _write_table(rows, output / f"tradeoff_{target.label}.csv")
    _plot(target, rows, best, scatter, output / f"tradeoff_{target.label}.png")
    for r in rows:
        error = f"{r['error']:.3g} {target.unit}" if "error" in r else "-"
        print(f"{target.label:6s} {r['name']:44s} {error:>10s}  wall {r['wall_s']:8.1f} s  {r['outcome'][:60]}")
    return target, rows, best, scatter


def _expected_cost(case: dict) -> float:
    """A rough relative cost of a run, to start the longest first: fluid particles x steps, times the passes of an
    implicit coupling (about five per window on the gate)."""
    area = sum((b["x"][1] - b["x"][0]) * (b["y"][1] - b["y"][0]) for b in case["water"]["blocks"])
    passes = 5.0 if case.get("coupling", {}).get("scheme") == "implicit" else 1.0
    return area / float(case["fluid"]["spacing"]) ** 2 * float(case["time"]["end"]) / float(case["time"]["dt"]) * passes
