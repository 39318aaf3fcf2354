"""`./mpsfem study stability --grid clearance`: the stability map's clearance rows. The default case's flexible plate
(`cases/small_wave_plate.toml`: 0.04 m thick, its underside 0.015 m above the still water) is moved down to the still
water (clearance zero: the plate lies on it) and into it (negative: partly submerged), the probes under it moving
with it; each run goes to the case's end and ends as the other rows of the map do (stable, stopped by a named guard,
or diverged; stability_study.py). Table OUTPUT/clearance_map.csv, plot OUTPUT/clearance_map.png.
"""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

from mpsfem_launch.run import INTERRUPTED, say
from mpsfem_launch.scene import ROOT

from .engine import run_cases
from .stability_study import COLOURS, _kind, _outcome, _reached_and_passes, _report

CLEARANCE_CASE = ROOT / "cases" / "small_wave_plate.toml"
# m, the plate's underside above the still water: the case's own, on the water, a quarter and half the plate's
# thickness under it.
CLEARANCES = (0.015, 0.0, -0.01, -0.02)
CLEARANCE_COLUMNS = ("name", "clearance_m", "outcome", "guard", "reached_s", "passes", "wall_s", "detail")


def still_water_level(case: dict) -> float:
    return max(block["y"][1] for block in case["water"]["blocks"])


def _plate(case: dict) -> dict:
    plates = [b for b in case.get("bodies", []) if b.get("flexible")]
    if len(plates) != 1 or plates[0]["start"][1] != plates[0]["end"][1]:
        raise SystemExit(f"study stability --grid clearance: {CLEARANCE_CASE} needs one horizontal flexible plate")
    return plates[0]


def clearance_case(case: dict, clearance: float, end: float | None) -> dict:
    """The case with its plate's underside CLEARANCE above the still water, and every probe that sat at or under the
    plate's underside moved by as much."""
    out = json.loads(json.dumps(case))  # deep copy
    plate = _plate(out)
    underside = plate["start"][1] - plate["thickness"] / 2
    shift = still_water_level(out) + clearance - underside
    plate["start"][1] += shift
    plate["end"][1] += shift
    for probe in out.get("probes", []):
        if probe.get("type") == "pressure" and probe["at"][1] <= underside + 1e-12:
            probe["at"][1] += shift
    out["fluid"]["output_every"] = 10**9  # the map needs the recording only
    out.setdefault("coupling", {})["record"] = "windows"
    if end is not None:
        out["time"]["end"] = end
    return out


def _name(clearance: float) -> str:
    return f"clearance{clearance:g}"


def _plot(rows: list[dict], file: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 2.8))
    for k, row in enumerate(rows):
        kind = _kind(row)
        x = 1e3 * float(row["clearance_m"])
        ax.scatter(x, 0, s=160, c=COLOURS[kind], edgecolors="k")
        label = f"{row['passes'] or '-'} passes" if kind == "stable" else \
            f"{row['guard'] or 'diverged'}\nat {float(row['reached_s']):.3g} s"
        ax.annotate(label, (x, 0), fontsize=7, ha="center", xytext=(0, 14 if k % 2 == 0 else -26),
                    textcoords="offset points")
    xs = [1e3 * float(r["clearance_m"]) for r in rows]
    ax.set_xlim(min(xs) - 5, max(xs) + 5)
    ax.set_ylim(-1, 1)
    ax.set_yticks([])
    ax.set(xlabel="plate underside above the still water [mm]",
           title="the default case's plate: green stable, orange a guard, red diverged")
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def clearance_stability_study(output: Path | None, end: float | None = None, scheduler: str | None = None,
                              workers: int = 1, clearances=CLEARANCES) -> int:
    with open(CLEARANCE_CASE, "rb") as f:
        case = tomllib.load(f)
    output = output or ROOT / "runs" / "study-stability-clearance"
    end = end if end is not None else float(case["time"]["end"])
    todo = [(_name(c), clearance_case(case, c, end)) for c in clearances
            if not (output / _name(c) / "done.json").exists()]
    say(f"study stability --grid clearance: {len(clearances)} runs, {len(todo)} to run, to t = {end:g} s")
    if run_cases("study stability", todo, output, scheduler, workers) == INTERRUPTED:
        say("study stability: interrupted; the same command runs the remaining ones")
        return INTERRUPTED
    rows = []
    for c in clearances:
        folder = output / _name(c)
        reached, passes = _reached_and_passes(folder / "run")
        summary, outcome, guard, detail = _outcome(folder, reached, end)
        rows.append({"name": _name(c), "clearance_m": c, "outcome": outcome, "guard": guard,
                     "reached_s": f"{reached:.6g}", "passes": "" if math.isnan(passes) else f"{passes:.3g}",
                     "wall_s": f"{summary['wall_s']:.1f}", "detail": detail})
    return _report(rows, CLEARANCE_COLUMNS, output / "clearance_map", _plot,
                   lambda r: f"{r['name']:18s} {r['outcome']:44s} passes {r['passes'] or '-':>5s} wall {r['wall_s']:>7s} s")
