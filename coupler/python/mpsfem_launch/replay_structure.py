"""`./mpsfem replay structure RUN`: test the structure alone on a run's recorded interface data.

The structure solver of RUN's case is run standalone on the nodal loads the coupler
recorded (`--loads RUN/interface.h5`); its displacement, velocity and acceleration histories
are then compared with the ones the coupled run recorded. Same loads and steps give the same
answer, so any difference beyond round-off means the solver (or its build) changed behaviour.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import h5py

from .recording import RecordingError, compare, describe, open_run, say, verdict

DEFAULT_TOLERANCE = 1e-9  # relative to the largest recorded value of each field
FIELDS = (("displacement", "m"), ("velocity", "m/s"), ("acceleration", "m/s^2"))


def replay_structure(run: Path, output: Path | None, tolerance: float | None = None) -> int:
    tolerance = DEFAULT_TOLERANCE if tolerance is None else tolerance
    try:
        r = open_run(run, output or run / "replay")
    except RecordingError as e:
        say(str(e))
        return 2
    r.scene.output.mkdir(parents=True, exist_ok=True)
    command = [*r.scene.structure, "--case", str(r.case), "--output", str(r.scene.output), "--loads", str(r.recording)]
    result = subprocess.run(command, stdout=subprocess.DEVNULL)
    if result.returncode != 0:
        say(f"the replay failed ({' '.join(command)})")
        return 1
    with r.open() as f:
        recorded = {name: f[f"structure/result/{name}"][()] for name, _ in FIELDS}
        ticks = f["structure/result/tick"][()]
        seconds_per_tick = float(f.attrs["seconds_per_tick"])
        window_ticks = int(f.attrs["fluid_dt_ticks"]) * int(f.attrs["substeps"])
    with h5py.File(r.scene.output / "structure.h5", "r", swmr=True) as f:
        replayed = {name: f[f"structure/{name}"][()] for name, _ in FIELDS}
    shape = recorded["displacement"].shape
    if replayed["displacement"].shape != shape:
        say(f"replay gave {replayed['displacement'].shape} displacement rows, the run recorded {shape}")
        return 1
    where = [f"window {tick // window_ticks} (t = {tick * seconds_per_tick:.6g} s)" for tick in ticks]
    comparisons = [compare(name, unit, recorded[name], replayed[name], tolerance) for name, unit in FIELDS]
    displacement = comparisons[0]
    outcome = verdict(comparisons, tolerance)
    print(f"replayed {shape[0] - 1} structure steps of {run}: largest displacement difference "
          f"{displacement.largest:.3e} m ({displacement.relative:.2e} of the largest displacement): {outcome}")
    for c in comparisons:
        print(describe(c, where, tolerance))
    return 0 if not outcome.startswith("DIFFERENT") else 1
