"""Where a coupled run that was cut short can go on: the latest window end at which every process saved its state.

- the fluid: a complete particle snapshot taken then (`snapshots/step_NNNNNN.h5`, written once its window was
  accepted; found by its time, so the run may go on with another time step or k than it stopped with);
- the structure: a row of `structure.h5` at that tick (fem-beam writes every accepted step, each a restart point);
- the coupler: the window in `interface.h5` (`windows/tick`).

The coupler then gets `--start-tick` and tells both solvers in CONFIG (protocol/SPEC.md, `start_ticks`).
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import h5py
import numpy as np
from mpsfem_protocol import SECONDS_PER_TICK


def _ticks(file: Path, dataset: str) -> set[int]:
    try:
        with h5py.File(file, "r", swmr=True) as f:
            return {int(t) for t in f[dataset][()]}
    except (OSError, KeyError):
        return set()


def complete_snapshots(output: Path) -> dict[int, Path]:
    """The snapshots that read back whole (a kill can cut the last one short), by time in ticks."""
    snapshots = {}
    for path in (output / "snapshots").glob("step_*.h5"):
        try:
            with h5py.File(path, "r") as f:
                if all(name in f for name in ("position", "velocity", "pressure", "kind", "id")):
                    snapshots[int(round(float(f.attrs["time"]) / SECONDS_PER_TICK))] = path
        except (OSError, KeyError, ValueError):
            continue
    return snapshots


def common_restart_tick(case_file: Path, output: Path) -> int:
    """The latest end of one of the case's windows (ticks) where the fluid, the structure and the coupler all have
    the run's state; 0 when there is none."""
    with open(case_file, "rb") as f:
        case = tomllib.load(f)
    dt_ticks = int(round(float(case["time"]["dt"]) / SECONDS_PER_TICK))
    window_ticks = dt_ticks * int(case.get("coupling", {}).get("substeps", 1))
    structure, coupler = _ticks(output / "structure.h5", "structure/tick"), _ticks(output / "interface.h5", "windows/tick")
    common = set(complete_snapshots(output)) & structure & coupler
    at_window_ends = [t for t in common if t > 0 and t % window_ticks == 0]
    return int(np.max(at_window_ends)) if at_window_ends else 0
