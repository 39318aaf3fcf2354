"""`./mpsfem replay structure RUN`: test a solver alone on a run's recorded interface data.

The structure solver of RUN's case is run standalone on the nodal loads the coupler
recorded (`--loads RUN/interface.h5`); its displacement history is then compared with
the one the coupled run recorded. Same loads and steps give the same answer, so any
difference beyond round-off means the solver (or its build) changed behaviour.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

from .scene import CaseError, load_scene


def replay_structure(run: Path, output: Path | None, tolerance: float = 1e-9) -> int:
    case, recording = run / "case.toml", run / "interface.h5"
    if not recording.exists():
        print(f"mpsfem: {recording}: no recorded interface data (is {run} the output folder of a coupled run?)", file=sys.stderr)
        return 2
    try:
        scene = load_scene(case, output or run / "replay")
    except CaseError as e:
        print(f"mpsfem: {e}", file=sys.stderr)
        return 2
    scene.output.mkdir(parents=True, exist_ok=True)
    command = [*scene.structure, "--case", str(case), "--output", str(scene.output), "--loads", str(recording)]
    result = subprocess.run(command, stdout=subprocess.DEVNULL)
    if result.returncode != 0:
        print(f"mpsfem: the replay failed ({' '.join(command)})", file=sys.stderr)
        return 1
    with h5py.File(recording, "r", swmr=True) as f:
        recorded = f["structure/result/displacement"][()]
    with h5py.File(scene.output / "structure.h5", "r", swmr=True) as f:
        replayed = f["structure/displacement"][()]
    if replayed.shape != recorded.shape:
        print(f"mpsfem: replay gave {replayed.shape} displacement rows, the run recorded {recorded.shape}", file=sys.stderr)
        return 1
    scale = max(float(np.max(np.abs(recorded))), 1e-300)
    difference = float(np.max(np.abs(replayed - recorded)))
    verdict = "same" if difference <= tolerance * scale else "DIFFERENT"
    print(f"replayed {recorded.shape[0] - 1} structure steps of {run}: largest displacement difference "
          f"{difference:.3e} m ({difference / scale:.2e} of the largest displacement): {verdict}")
    return 0 if verdict == "same" else 1
