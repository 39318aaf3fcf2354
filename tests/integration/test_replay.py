"""`mpsfem replay structure RUN` reruns the structure alone on the recorded loads and
says whether it reproduces the coupled run."""

from __future__ import annotations

import os
import subprocess
import sys

import h5py

from coupled_runs import ROOT, launch

CASE = ROOT / "structure-fem" / "tests" / "cases" / "clamped_plate_static.toml"


def replay(run):
    return subprocess.run([sys.executable, "-m", "mpsfem_launch", "replay", "structure", str(run)],
                          capture_output=True, text=True, timeout=60, env=dict(os.environ))


def test_replay_reproduces_the_run_and_notices_a_changed_load(tmp_path):
    run = tmp_path / "run"
    assert launch(CASE, run).returncode == 0
    same = replay(run)
    assert same.returncode == 0 and "difference 0.000e+00 m" in same.stdout and ": same" in same.stdout, same.stdout
    with h5py.File(run / "interface.h5", "r+") as f:  # one load, 1% larger
        f["structure/advance/force"][10, 5, 1] *= 1.01
    changed = replay(run)
    assert changed.returncode == 1 and "DIFFERENT" in changed.stdout, changed.stdout + changed.stderr
