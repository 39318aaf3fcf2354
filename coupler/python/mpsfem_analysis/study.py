"""`./mpsfem study coupling [CASE]`: the cost and the accuracy of k, the number of fluid steps
per structure step, measured on one case.

Each k runs into OUTPUT/k<k>/ and is skipped when it already finished there, so a study
that stopped (or was stopped) goes on where it left off. The table (OUTPUT/coupling_study.md)
and the plot (OUTPUT/coupling_study.png) are written from whatever runs are complete. The runs go
one after the other here, or as tasks of a dask cluster (`--workers N`, `--scheduler ADDRESS`:
engine.py), with the same table but for the wall times.
"""

from __future__ import annotations

import json
import math
import time
import tomllib
from pathlib import Path

import tomli_w

from mpsfem_launch.run import DEMO, INTERRUPTED, run_case, say
from mpsfem_launch.scene import ROOT
from mpsfem_protocol import SECONDS_PER_TICK

from .coupling_metrics import Recording, difference_against, fluid_work, largest_motion_node, structure_work
from .engine import launch_command, run_all

DEFAULT_K = (1, 2, 5, 10, 20, 50)


def _write_variant(case: dict, k: int, folder: Path, end: float | None) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    variant = json.loads(json.dumps(case))  # deep copy
    variant.setdefault("coupling", {})["substeps"] = k
    variant["coupling"]["record"] = "all"
    if end is not None:
        variant["time"]["end"] = end
    case_file = folder / "case.toml"
    case_file.write_bytes(tomli_w.dumps(variant).encode())
    return case_file


def _finished(summary: dict, folder: Path) -> dict:
    if summary["exit"] != INTERRUPTED:  # a run stopped from outside runs again (from t = 0: its wall time stays whole)
        (folder / "done.json").write_text(json.dumps(summary) + "\n")
    return summary


def _run_one(case: dict, k: int, folder: Path, end: float | None) -> dict:
    done = folder / "done.json"
    if done.exists():
        return json.loads(done.read_text())
    case_file = _write_variant(case, k, folder, end)
    started = time.monotonic()
    code = run_case(case_file, folder / "run")
    return _finished({"k": k, "exit": code, "wall_s": time.monotonic() - started}, folder)


def _run_on_cluster(case: dict, ks: list[int], output: Path, end: float | None, scheduler: str | None,
                    workers: int) -> list[dict]:
    todo = [k for k in ks if not (output / f"k{k}" / "done.json").exists()]
    tasks = [(launch_command(_write_variant(case, k, output / f"k{k}", end), output / f"k{k}" / "run"),
              output / f"k{k}" / "launcher.log") for k in todo]
    say(f"study: {len(todo)} runs on {'the cluster at ' + scheduler if scheduler else f'{workers} local workers'}")
    for index, result in run_all(tasks, scheduler, workers):
        _finished({"k": todo[index], **result}, output / f"k{todo[index]}")
    return [json.loads((output / f"k{k}" / "done.json").read_text()) for k in ks]


def _figures(summary: dict, folder: Path, reference: Recording | None, node: int | None) -> dict:
    row = dict(summary)
    recording_file = folder / "run" / "interface.h5"
    if not recording_file.exists():
        return row
    r = Recording.read(recording_file)
    row["simulated_s"] = float(r.ticks[-1]) * SECONDS_PER_TICK
    row["jump_m"] = float(r.jump.max())
    row["passes"] = float(r.iterations[1:].mean()) if len(r.iterations) > 1 else float("nan")
    try:
        row["work_fluid_J"] = fluid_work(r)
        blow_up_signs = (row["jump_m"], row["work_fluid_J"])
    except ValueError:  # the substeps were not recorded, or a pack left their velocities out: no fluid side
        row["work_fluid_J"] = float("nan")
        blow_up_signs = (row["jump_m"],)
    row["work_structure_J"] = structure_work(r)
    if reference is not None and node is not None:
        row["difference"] = difference_against(r, reference, node)
    row["stable"] = summary["exit"] == 0 and all(math.isfinite(v) for v in blow_up_signs)
    return row


def _table(rows: list[dict], case: Path) -> str:
    lines = [
        f"# Coupling study: {case.name}",
        "",
        "k = fluid steps per structure step. difference: largest deviation of the most-moving node's (u, v)",
        "from the k = 1 run at common times, relative to its largest k = 1 motion. jump: largest gap between",
        "extrapolated and computed interface positions at a window's end. work: energy passed across the",
        "interface, from the fluid's pressures on the moving points and from the nodal loads on the structure.",
        "passes: passes over each window, on average (1 in the staggered scheme). reached: simulated time at the end.",
        "",
        "| k | stable | wall time [s] | difference vs k=1 | jump [m] | work, fluid side [J/m] | work, structure side [J/m] | mismatch | passes | reached [s] |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        if "work_fluid_J" not in row:
            lines.append(f"| {row['k']} | no (exit {row['exit']}) | {row['wall_s']:.1f} | | | | | | | |")
            continue
        wf, ws = row["work_fluid_J"], row["work_structure_J"]
        mismatch = abs(wf - ws) / max(abs(wf), abs(ws), 1e-300)
        lines.append(
            f"| {row['k']} | {'yes' if row['stable'] else 'no'} | {row['wall_s']:.1f} | {row.get('difference', float('nan')):.2e} "
            f"| {row['jump_m']:.2e} | {wf:.4e} | {ws:.4e} | {mismatch:.1e} | {row['passes']:.2f} | {row['simulated_s']:.4f} |"
        )
    return "\n".join(lines) + "\n"


def _plot(rows: list[dict], file: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    done = [r for r in rows if "work_fluid_J" in r]
    if not done:
        return
    stable = [r for r in done if r["stable"]]
    failed = [r for r in done if not r["stable"]]  # drawn apart: their figures cover a shorter run
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    panels = [(axes[0], "difference", "difference vs k = 1", "accuracy", stable[1:]),
              (axes[1], "jump_m", "position jump [m]", "interface jump", stable),
              (axes[2], "wall_s", "wall time [s]", "cost", stable)]
    for ax, key, label, title, shown in panels:
        ax.plot([r["k"] for r in shown], [max(r[key], 1e-16) for r in shown], "o-", label="stable")
        if failed:
            ax.plot([r["k"] for r in failed], [max(r.get(key, float("nan")), 1e-16) for r in failed], "rx",
                    label="stopped early")
        ax.set_xscale("log")
        if key != "wall_s":
            ax.set_yscale("log")
        ax.set(xlabel="k", ylabel=label, title=title)
        ax.set_xticks([r["k"] for r in done], [str(r["k"]) for r in done])
        ax.legend(fontsize=7)
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    plt.close(fig)


def coupling_study(case_file: Path | None, ks: list[int], output: Path | None, end: float | None = None,
                   scheduler: str | None = None, workers: int = 1) -> int:
    case_file = (case_file or DEMO).resolve()
    with open(case_file, "rb") as f:
        case = tomllib.load(f)
    output = output or ROOT / "runs" / f"study-coupling-{case_file.stem}"
    ks = sorted(set(ks))
    if scheduler or workers > 1:
        summaries = _run_on_cluster(case, ks, output, end, scheduler, workers)
    else:
        summaries = []
        for k in ks:
            say(f"study: k = {k}")
            summaries.append(_run_one(case, k, output / f"k{k}", end))
            if summaries[-1]["exit"] == INTERRUPTED:
                say("study: interrupted; the same command runs the remaining k")
                return INTERRUPTED
    reference = node = None
    reference_file = output / f"k{ks[0]}" / "run" / "interface.h5"
    if reference_file.exists():
        reference = Recording.read(reference_file)
        node = largest_motion_node(reference)
    rows = [_figures(s, output / f"k{s['k']}", reference, node) for s in summaries]
    table = _table(rows, case_file)
    (output / "coupling_study.md").write_text(table)
    _plot(rows, output / "coupling_study.png")
    print(table)
    say(f"study: table and plot in {output}")
    return 0 if all(r.get("stable") for r in rows) else 1
