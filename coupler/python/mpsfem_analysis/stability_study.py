"""`./mpsfem study stability`: where the coupling holds, as a map over the structure-to-fluid density ratio, the
coupling scheme and k, plus the stiffness extremes, on one small coupled case (the elastic gate by default, at
its own spacing, its first 0.02 s: 400 windows at k = 1, four at k = 100; a minute or two per run).

Every run ends as one of
- `stable`: it reached the end time;
- `stopped by guard NAME at t`: a guard of one of the programs stopped it, NAME from GUARDS, with the guard's own
  message (quantity and place) beside it;
- `diverged at t`: it stopped any other way (a crash, a failed solve), with the last line of the process that
  stopped first.
`--grid fluid` maps the fluid alone instead: the wave tank (`cases/wave_tank_dx0.015.toml` at l0 = 0.03 m, its first
4 s) over the wave's steepness H/L up to breaking, Courant-limited, and at one steepness over fixed steps up to and
past the Courant limit.
Each run lives in OUTPUT/<name>/ (case.toml, run/, launcher.log, done.json) and is skipped when it finished there,
so the study resumes. The runs go one after the other, or as tasks of a dask cluster (`--workers N`, `--scheduler
ADDRESS`: engine.py). The table is OUTPUT/map.csv, the plot OUTPUT/map.png (fluid: fluid_map.csv, fluid_map.png).
"""

from __future__ import annotations

import csv
import json
import math
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

from mpsfem_launch.run import INTERRUPTED, say
from mpsfem_launch.scene import ROOT
from mpsfem_protocol import SECONDS_PER_TICK

from .coupling_metrics import Recording
from .engine import run_cases
from .wave_analysis import wave_from_case
from .wave_study import UNREADABLE, read_fluid

BASE_CASE = ROOT / "cases" / "elastic_gate.toml"
DEFAULT_END = 0.02
DEFAULT_DENSITIES = (100.0, 1100.0, 8000.0)
DEFAULT_K = (1, 10, 100)
SCHEMES = ("staggered", "aitken", "iqn-ils")
# The stiffness extremes, run at the case's own density and k = 10: a gate that bends by about the water depth, and
# a steel one whose first period lies far below the structure step.
STIFFNESS_E = (0.1e6, 200e9)
STIFFNESS_K = 10

FLUID_CASE = ROOT / "cases" / "wave_tank_dx0.015.toml"
FLUID_SPACING = 0.03
FLUID_END = 4.0
FLUID_STEEPNESS = (0.03, 0.07, 0.10, 0.13)  # H/L of the linear wave; 0.12-0.14 breaks
FLUID_FIXED_DT = (2e-3, 4e-3, 8e-3)  # s, at FLUID_DT_STEEPNESS: past Courant 0.2 from 3, 1.5, 0.75 m/s at l0 = 0.03 m
FLUID_DT_STEEPNESS = 0.07

# A guard's name and the words its message is told apart by (in the order tried: the first match names it).
GUARDS = (
    ("not_finite", "is not finite"),
    ("max_speed", "above the safe speed"),
    ("courant", "gives Courant number"),
    ("ppe_residual", "the pressure solve"),
    ("interface_residual", "did not converge: no pass came within"),
    ("structure_newton", "Newton did not converge"),
    ("structure_energy", "the energy of the structure grew"),
)

COLUMNS = ("name", "density", "density_ratio", "E", "scheme", "k", "outcome", "guard", "reached_s", "passes",
           "wall_s", "detail")
FLUID_COLUMNS = ("name", "steepness", "height_m", "spacing", "dt", "outcome", "guard", "reached_s", "wall_s", "detail")


@dataclass(frozen=True)
class Variant:
    density: float
    scheme: str
    k: int
    E: float | None = None  # None: the case's own

    @property
    def name(self) -> str:
        stiffness = "" if self.E is None else f"-E{self.E:g}"
        return f"rho{self.density:g}-{self.scheme}-k{self.k}{stiffness}"


@dataclass(frozen=True)
class FluidVariant:
    steepness: float
    dt: float | None  # None: Courant-limited, at most the case's dt

    @property
    def name(self) -> str:
        return f"steep{self.steepness:g}-{'courant' if self.dt is None else f'dt{self.dt:g}'}"


def fluid_grid() -> list[FluidVariant]:
    runs = [FluidVariant(s, None) for s in FLUID_STEEPNESS]
    return runs + [FluidVariant(FLUID_DT_STEEPNESS, dt) for dt in FLUID_FIXED_DT]


def fluid_variant_case(case: dict, v: FluidVariant, wavelength: float, spacing: float, end: float) -> dict:
    out = json.loads(json.dumps(case))
    out["time"]["end"] = end
    out["fluid"]["spacing"] = spacing
    out["fluid"]["output_every"] = 10**9
    out["wavemaker"]["height"] = v.steepness * wavelength
    out["fluid"]["adaptive_time_step"] = v.dt is None
    if v.dt is not None:
        out["time"]["dt"] = v.dt
    return out


def grid(densities, ks, stiffness=STIFFNESS_E, schemes=SCHEMES, case_density: float = 1100.0) -> list[Variant]:
    runs = [Variant(rho, scheme, k) for rho in densities for scheme in schemes for k in ks]
    runs += [Variant(case_density, scheme, STIFFNESS_K, E) for E in stiffness for scheme in schemes]
    return runs


def variant_case(case: dict, v: Variant, spacing: float | None, end: float) -> dict:
    """The case with one run's density, scheme, k and (where given) Young's modulus on its flexible bodies."""
    out = json.loads(json.dumps(case))  # deep copy
    out["time"]["end"] = end
    if spacing is not None:
        out["fluid"]["spacing"] = spacing
    out["fluid"]["output_every"] = 10**9  # no snapshots but the first: the map needs the recording only
    coupling = out.setdefault("coupling", {})
    coupling["substeps"] = v.k
    coupling["record"] = "windows"
    if v.scheme == "staggered":
        coupling["scheme"] = "staggered"
        coupling.pop("implicit", None)
    else:
        coupling["scheme"] = "implicit"
        coupling.setdefault("implicit", {})["acceleration"] = v.scheme
    for body in out.get("bodies", []):
        if body.get("flexible"):
            body["material"]["density"] = v.density
            if v.E is not None:
                body["material"]["E"] = v.E
    return out


def classify(exit_code: int, log_text: str, reached: float, end: float) -> tuple[str, str, str]:
    """(outcome, guard, detail) of a finished run from its exit code and its launcher's output."""
    if exit_code == 0 and reached >= end * (1 - 1e-9):
        return "stable", "", ""
    lines = [line.strip() for line in log_text.splitlines() if line.strip()]
    for guard, words in GUARDS:
        for line in lines:
            if words in line:
                return f"stopped by guard {guard} at {reached:.4g} s", guard, line
    # The launcher's headline names the process that stopped first; the line after it, that process's last words.
    headline = next((k for k, line in enumerate(lines) if "run failed:" in line), None)
    if headline is None:
        return f"diverged at {reached:.4g} s", "", lines[-1] if lines else f"exit {exit_code}"
    said = lines[headline + 1] if headline + 1 < len(lines) else ""
    return f"diverged at {reached:.4g} s", "", f"{lines[headline]} | {said}" if said else lines[headline]


def _reached_and_passes(run: Path) -> tuple[float, float]:
    """The simulated time the recording reached and the mean passes per window (NaN where unreadable)."""
    try:
        r = Recording.read(run / "interface.h5")
    except (OSError, KeyError, ValueError):
        return 0.0, math.nan
    if len(r.ticks) == 0:
        return 0.0, math.nan
    passes = float(r.iterations[1:].mean()) if len(r.iterations) > 1 else math.nan
    return float(r.ticks[-1]) * SECONDS_PER_TICK, passes


def _fluid_reached(run: Path) -> float:
    """The simulated time of the fluid's last recorded step (0 where there is none)."""
    try:
        steps, _ = read_fluid(run / "fluid.h5")
    except UNREADABLE:
        return 0.0
    return float(steps[-1, 0]) if len(steps) else 0.0


def _outcome(folder: Path, reached: float, end: float) -> tuple[dict, str, str, str]:
    summary = json.loads((folder / "done.json").read_text())
    log = folder / "launcher.log"
    outcome, guard, detail = classify(summary["exit"], log.read_text(errors="replace") if log.exists() else "",
                                      reached, end)
    detail = re.sub(r"\s+", " ", detail.replace(f"{folder}/", "")).removeprefix("mpsfem: ")[:300]
    return summary, outcome, guard, detail


def _fluid_row(v: FluidVariant, folder: Path, end: float, height: float, spacing: float) -> dict:
    reached = _fluid_reached(folder / "run")
    summary, outcome, guard, detail = _outcome(folder, reached, end)
    return {"name": v.name, "steepness": v.steepness, "height_m": f"{height:.4g}", "spacing": spacing,
            "dt": "courant" if v.dt is None else v.dt, "outcome": outcome, "guard": guard, "reached_s": f"{reached:.6g}",
            "wall_s": f"{summary['wall_s']:.1f}", "detail": detail}


def _row(v: Variant, folder: Path, end: float, fluid_density: float) -> dict:
    reached, passes = _reached_and_passes(folder / "run")
    summary, outcome, guard, detail = _outcome(folder, reached, end)
    return {"name": v.name, "density": v.density, "density_ratio": v.density / fluid_density,
            "E": "" if v.E is None else v.E, "scheme": v.scheme, "k": v.k, "outcome": outcome, "guard": guard,
            "reached_s": f"{reached:.6g}", "passes": "" if math.isnan(passes) else f"{passes:.3g}",
            "wall_s": f"{summary['wall_s']:.1f}", "detail": detail}


COLOURS = {"stable": "tab:green", "guard": "tab:orange", "diverged": "tab:red"}


def _kind(row: dict) -> str:
    """A row's outcome as the plots colour it."""
    return "stable" if row["outcome"] == "stable" else ("guard" if row["guard"] else "diverged")


def _plot(rows: list[dict], file: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(SCHEMES), figsize=(4 * len(SCHEMES), 3.6), sharey=True)
    for ax, scheme in zip(axes, SCHEMES):  # every scheme's panel, so that maps of different studies compare
        for row in rows:
            if row["scheme"] != scheme or row["E"] != "":
                continue
            kind = _kind(row)
            ax.scatter(row["density_ratio"], row["k"], s=140, c=COLOURS[kind], edgecolors="k")
            if kind != "stable":
                ax.annotate(f"{float(row['reached_s']):.3g} s", (row["density_ratio"], row["k"]), fontsize=7,
                            xytext=(6, 6), textcoords="offset points")
        ax.set(xscale="log", yscale="log", xlabel="structure / fluid density", title=scheme)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("k (fluid steps per structure step)")
    handles = [axes[0].scatter([], [], c=colour, edgecolors="k", label={"guard": "stopped by a guard"}.get(kind, kind))
               for kind, colour in COLOURS.items()]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(file, dpi=120)
    plt.close(fig)


def _report(rows: list[dict], columns, stem: Path, plot, line) -> int:
    """The table (STEM.csv), the plot (STEM.png) and one printed line per run."""
    with open(stem.with_suffix(".csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    plot(rows, stem.with_suffix(".png"))
    for row in rows:
        print(line(row))
    say(f"study stability: table and plot in {stem.parent}")
    return 0


def stability_study(output: Path | None, densities, ks, spacing: float | None = None, end: float = DEFAULT_END,
                    case_file: Path | None = None, scheduler: str | None = None, workers: int = 1,
                    stiffness=STIFFNESS_E, schemes=SCHEMES) -> int:
    case_file = (case_file or BASE_CASE).resolve()
    with open(case_file, "rb") as f:
        case = tomllib.load(f)
    output = output or ROOT / "runs" / "study-stability"
    flexible = [b for b in case.get("bodies", []) if b.get("flexible")]
    if not flexible:
        raise SystemExit(f"study stability: {case_file} has no flexible body to vary")
    variants = grid(densities, ks, stiffness, schemes, case_density=float(flexible[0]["material"]["density"]))
    todo = [(v.name, variant_case(case, v, spacing, end)) for v in variants
            if not (output / v.name / "done.json").exists()]
    l0 = spacing if spacing is not None else case["fluid"]["spacing"]
    say(f"study stability: {len(variants)} runs, {len(todo)} to run, l0 = {l0:g} m, to t = {end:g} s")
    if run_cases("study stability", todo, output, scheduler, workers) == INTERRUPTED:
        say("study stability: interrupted; the same command runs the remaining ones")
        return INTERRUPTED
    fluid_density = float(case.get("fluid", {}).get("density", 1000.0))
    rows = [_row(v, output / v.name, end, fluid_density) for v in variants if (output / v.name / "done.json").exists()]
    return _report(rows, COLUMNS, output / "map", _plot,
                   lambda r: f"{r['name']:32s} {r['outcome']:44s} passes {r['passes'] or '-':>5s} wall {r['wall_s']:>7s} s")


def _fluid_plot(rows: list[dict], file: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    steps = ["courant"] + [f"{dt:g}" for dt in FLUID_FIXED_DT]
    for row in rows:
        y = steps.index("courant" if row["dt"] == "courant" else f"{float(row['dt']):g}")
        kind = _kind(row)
        ax.scatter(float(row["steepness"]), y, s=140, c=COLOURS[kind], edgecolors="k")
        if kind != "stable":
            ax.annotate(f"{row['guard'] or 'diverged'} at {float(row['reached_s']):.3g} s",
                        (float(row["steepness"]), y), fontsize=7, xytext=(6, 6), textcoords="offset points")
    ax.set_yticks(range(len(steps)), ["Courant-limited"] + [f"fixed {s} s" for s in steps[1:]])
    ax.set(xlabel="wave steepness H/L", title="wave tank, l0 = 0.03 m: green stable, orange a guard")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def fluid_stability_study(output: Path | None, spacing: float | None = None, end: float | None = None,
                          scheduler: str | None = None, workers: int = 1) -> int:
    """The fluid rows of the map: the wave tank over steepness and time step (FLUID_* above)."""
    with open(FLUID_CASE, "rb") as f:
        case = tomllib.load(f)
    output = output or ROOT / "runs" / "study-stability-fluid"
    spacing = spacing or FLUID_SPACING
    end = end or FLUID_END
    wavelength = wave_from_case(case).wavelength
    variants = fluid_grid()
    todo = [(v.name, fluid_variant_case(case, v, wavelength, spacing, end)) for v in variants
            if not (output / v.name / "done.json").exists()]
    say(f"study stability --grid fluid: {len(variants)} runs, {len(todo)} to run, l0 = {spacing:g} m, to t = {end:g} "
        f"s, L = {wavelength:.3f} m")
    if run_cases("study stability", todo, output, scheduler, workers) == INTERRUPTED:
        say("study stability: interrupted; the same command runs the remaining ones")
        return INTERRUPTED
    rows = [_fluid_row(v, output / v.name, end, v.steepness * wavelength, spacing) for v in variants
            if (output / v.name / "done.json").exists()]
    return _report(rows, FLUID_COLUMNS, output / "fluid_map", _fluid_plot,
                   lambda r: f"{r['name']:24s} H = {r['height_m']:>6s} m  {r['outcome']:44s} wall {r['wall_s']:>7s} s")
