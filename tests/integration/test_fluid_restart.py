"""A fluid-only run resumed from its output goes on as if it had never stopped: a run to 0.08 s
resumed to 0.16 s is one straight run to 0.16 s bit for bit, and a snapshot cut short by a kill is
skipped (and removed) rather than read."""

from __future__ import annotations

import os
import subprocess
import time
from pathlib import Path

import h5py
import numpy as np

from mpsfem_launch.scene import BUILD

FLUID = BUILD / "fluid-mps" / "mpsfem-fluid"

CASE = """
[fluid]
solver = "mps"
spacing = 0.02
output_every = 50
[tank]
width = 0.4
height = 0.4
[[water.blocks]]
x = [0.0, 0.2]
y = [0.0, 0.3]
[wavemaker]
type = "piston"
height = 0.02
period = 0.8
ramp_periods = 0.5
[[probes]]
name = "bottom"
type = "pressure"
at = [0.1, 0.01]
[time]
end = {end}
dt = 8e-4
"""


def run(tmp: Path, name: str, end: float, output: Path, resume: bool = False) -> subprocess.CompletedProcess:
    case = tmp / f"{name}.toml"
    case.write_text(CASE.format(end=end))
    args = [str(FLUID), "--case", str(case), "--output", str(output)] + (["--resume"] if resume else [])
    started = time.monotonic()
    result = subprocess.run(args, capture_output=True, text=True, timeout=300, env={**os.environ, "OMP_NUM_THREADS": "1"})
    result.wall_ms = 1e3 * (time.monotonic() - started)
    assert result.returncode == 0, result.stderr
    return result


def last_snapshot(output: Path) -> dict[str, np.ndarray]:
    path = sorted((output / "snapshots").glob("step_*.h5"))[-1]
    with h5py.File(path, "r") as f:
        order = np.argsort(f["id"][()])
        return {"time": f.attrs["time"], **{k: f[k][()][order] for k in ("position", "pressure", "body")}}


def test_resumed_run_matches_a_straight_run_and_skips_a_broken_snapshot(tmp_path):
    straight, resumed = tmp_path / "straight", tmp_path / "resumed"
    straight_run = run(tmp_path, "straight", 0.16, straight)
    run(tmp_path, "first", 0.08, resumed)
    (resumed / "snapshots" / "step_000999.h5").write_bytes(b"cut short by a kill")
    result = run(tmp_path, "second", 0.16, resumed, resume=True)
    assert "resuming from" in result.stderr and "step_000100.h5" in result.stderr

    assert not (resumed / "snapshots" / "step_000999.h5").exists()
    a, b = last_snapshot(straight), last_snapshot(resumed)
    assert abs(a["time"] - 0.16) < 1e-9 and abs(b["time"] - 0.16) < 1e-9
    assert (a["body"] == -2).sum() > 0 and np.array_equal(a["body"], b["body"])  # the paddle kept its tag
    # Bit for bit, with the default solver (cg-amg, which keeps its hierarchy between steps): both runs start a
    # new pressure solver at the restart point, and its set-up decisions are counted in iterations, not time.
    assert np.array_equal(a["position"], b["position"]) and np.array_equal(a["pressure"], b["pressure"])

    # The probe series is one continuous record: every step once, in order, the same values.
    with h5py.File(straight / "fluid.h5", "r") as f, h5py.File(resumed / "fluid.h5", "r") as g:
        sa, sb = f["probes/bottom"][()], g["probes/bottom"][()]
    assert sa.shape == sb.shape == (200, 2)
    assert np.all(np.diff(sb[:, 0]) > 0)
    assert np.array_equal(sa, sb)
    assert (resumed / "snapshots.xdmf").read_text().count("<Grid Name=\"t") == 5  # steps 0, 50, 100, 150, 200

    # The step series: the step's outcome, then its phases' wall-clock ms, which fit in the run's wall time.
    with h5py.File(straight / "fluid.h5", "r") as f:
        steps, columns = f["steps"][()], f.attrs["steps_columns"]
    columns = (columns.decode() if isinstance(columns, bytes) else str(columns)).split()
    assert steps.shape == (200, len(columns)) and columns[7:] == [
        "ms_neighbours", "ms_assembly", "ms_ppe_setup", "ms_ppe_solve", "ms_rest"]
    phases = steps[:, 7:]
    assert np.all(np.isfinite(phases)) and np.all(phases >= 0)
    assert 0 < phases.sum() < straight_run.wall_ms
