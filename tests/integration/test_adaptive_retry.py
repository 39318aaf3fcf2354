"""An adaptive run takes a step again in halves when the step it chose from the speeds before it breaks the
Courant limit (a particle kicked hard within the step), instead of stopping, and records it as one step. A
fixed-step run still stops with the diagnosis.

The case: a water block released in mid-air under a gravity of 1e4 m/s^2 (unphysical on purpose), l0 = 0.02 m,
dt at most 1e-3 s. From rest the adaptive step is the largest one, 1e-3 s, after which the water falls at
g dt = 10 m/s: Courant 0.5 against the limit 0.2. Halved, 0.125: the first half is taken at 5e-4 s; the second
half ends at 10 m/s (Courant 0.25), so it is taken as two quarters: three pieces.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import h5py
import pytest

from mpsfem_launch.scene import BUILD

FLUID = BUILD / "fluid-mps" / "mpsfem-fluid"

CASE = """
[fluid]
solver = "mps"
spacing = 0.02
gravity = [0.0, -1.0e4]
adaptive_time_step = {adaptive}
max_speed = 1000.0
[tank]
width = 0.2
height = 0.3
[[water.blocks]]
x = [0.0, 0.2]
y = [0.15, 0.25]
[time]
end = 1e-3
dt = 1e-3
"""


def run(tmp: Path, adaptive: bool) -> subprocess.CompletedProcess:
    case = tmp / "case.toml"
    case.write_text(CASE.format(adaptive=str(adaptive).lower()))
    return subprocess.run([str(FLUID), "--case", str(case), "--output", str(tmp / "run")], capture_output=True,
                          text=True, timeout=120, env={**os.environ, "OMP_NUM_THREADS": "1"})


def test_an_adaptive_step_that_breaks_the_courant_limit_is_taken_again_smaller(tmp_path):
    result = run(tmp_path, adaptive=True)
    assert result.returncode == 0, result.stderr
    assert "took the step of 0.001 s in 3 pieces" in result.stderr, result.stderr
    with h5py.File(tmp_path / "run" / "fluid.h5", "r") as f:
        steps = f["steps"][()]
    assert len(steps) == 1
    assert steps[0, 0] == pytest.approx(1e-3, rel=1e-12)  # time: the whole interval was covered
    assert steps[0, 1] == pytest.approx(1e-3, rel=1e-12)  # dt: the interval, counted as one step


def test_a_fixed_step_that_breaks_it_stops_the_run(tmp_path):
    result = run(tmp_path, adaptive=False)
    assert result.returncode != 0 and "Courant number" in result.stderr, result.stderr
