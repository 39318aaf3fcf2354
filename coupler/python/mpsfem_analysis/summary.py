"""The one-page figure a finished run ends with (`RUN/summary.png`): what a coastal engineer looks at first.

Three panels against time, each drawn only where the run has the data:
- the water level at each level probe (eta = level - still-water depth when the case has a wavemaker);
- the pressure at the pressure probe nearest the middle of the first body (raw samples, no filtering);
- the mid-span displacement normal to each body (the structure's results at the window ends).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .plot import NO_FILTERING, _plt, middle_node, probe_kinds, read_body_displacements, read_case, read_probes
from .wave_analysis import wave_from_case

SUMMARY = "summary.png"


def _body_middle(case: dict) -> np.ndarray | None:
    bodies = case.get("bodies", [])
    if not bodies:
        return None
    return 0.5 * (np.asarray(bodies[0]["start"], float) + np.asarray(bodies[0]["end"], float))


def _mid_body_probe(pressures: list[dict], middle: np.ndarray | None) -> dict | None:
    if not pressures:
        return None
    if middle is None:
        return pressures[0]
    return min(pressures, key=lambda p: float(np.linalg.norm(np.asarray(p["at"], float) - middle)))


def _normal_displacement(record: dict, b: int) -> tuple[np.ndarray, float]:
    nodes, body, d = record["nodes"], record["body"], record["displacement"]
    mine = np.flatnonzero(body == b)
    along = nodes[mine[-1]] - nodes[mine[0]]
    normal = np.array([-along[1], along[0]]) / np.linalg.norm(along)
    node = middle_node(nodes, body, b)
    return d[:, node, :2] @ normal, float(nodes[node, 0])


def write_summary(run: Path) -> Path | None:
    """Writes run/summary.png; returns its path, or None when the run has no probes to draw."""
    case = read_case(run)
    probes = read_probes(run) if (run / "fluid.h5").exists() else {}
    pressures, levels = probe_kinds(case, probes)
    record = read_body_displacements(run / "interface.h5") if (run / "interface.h5").exists() else None
    if not (levels or pressures):
        return None  # not a scene with probes (the analytic demo, say)
    panels = [bool(levels), bool(pressures), record is not None]
    plt = _plt()
    fig, axes = plt.subplots(sum(panels), 1, figsize=(9, 2.4 * sum(panels)), sharex=True, squeeze=False)
    axes = list(axes[:, 0])
    if levels:
        ax = axes.pop(0)
        wave = wave_from_case(case)  # the solver's still-water depth (wave_analysis: one owner of the rule)
        depth = wave.depth if wave is not None else None
        for p in levels:
            t, level = probes[p["name"]][:, 0], probes[p["name"]][:, 1]
            ax.plot(t, level - depth if depth is not None else level, lw=0.8, label=f"{p['name']} (x = {p['x']} m)")
        ax.set_ylabel("eta [m]" if depth is not None else "level [m]")
        ax.legend(fontsize=7, loc="upper left")
    if pressures:
        ax = axes.pop(0)
        probe = _mid_body_probe(pressures, _body_middle(case))
        data = probes[probe["name"]]
        ax.plot(data[:, 0], data[:, 1] / 1e3, lw=0.6, label=f"{probe['name']} at {tuple(probe['at'])} m, {NO_FILTERING}")
        ax.set_ylabel("p [kPa]")
        ax.legend(fontsize=7, loc="upper left")
    if record is not None:
        ax = axes.pop(0)
        for b in np.unique(record["body"]):
            w, x = _normal_displacement(record, b)
            name = record["names"][b] if b < len(record["names"]) else str(b)
            ax.plot(record["t"], w * 1e3, lw=0.8, label=f"{name}, mid-span (x = {x:.3f} m), normal to the body")
        ax.set_ylabel("w [mm]")
        ax.legend(fontsize=7, loc="upper left")
    fig.axes[-1].set_xlabel("t [s]")
    fig.axes[0].set_title(case.get("run", {}).get("name", run.name), fontsize=9)
    for ax in fig.axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    file = run / SUMMARY
    fig.savefig(file, dpi=120)
    plt.close(fig)
    return file
