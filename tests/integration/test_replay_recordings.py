"""Each solver alone on the short coupled runs recorded under tests/data/ (tests/data/README.md): `replay structure`
on the recorded loads and `replay fluid` on the recorded structure motion must give the recorded answers bit for bit,
so a change that alters a solver's answer fails here with the field and the window where it first differs. Both the
recordings and these replays use one OpenMP thread: the fluid's answer depends on the thread count, which a run does
not record."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tomllib

import h5py
import pytest

from coupled_runs import ROOT, write_case

DATA = ROOT / "tests" / "data"
RECORDINGS = sorted(p.name for p in DATA.iterdir() if (p / "interface.h5").exists())
REGENERATE = ("if the solver's answer was meant to change (a scheme change, a fix), make the recordings again with "
              "tests/data/regenerate.sh and commit them with the change (tests/data/README.md)")


def replay(solver: str, run, output, *extra: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    return subprocess.run([sys.executable, "-m", "mpsfem_launch", "replay", solver, str(run), "--output", str(output),
                           *extra], capture_output=True, text=True, timeout=120, env=env)


def test_there_are_recordings_of_both_solvers_with_repeated_windows():
    assert {"hydrostatic_plate_coarse", "fake_plate_implicit"} <= set(RECORDINGS), RECORDINGS
    for name in RECORDINGS:
        with h5py.File(DATA / name / "interface.h5", "r") as f:
            assert str(f.attrs["scheme"], "ascii") == "implicit" and f["windows/iterations"][1:].max() > 1, name


@pytest.mark.parametrize("solver", ["structure", "fluid"])
@pytest.mark.parametrize("recording", RECORDINGS)
def test_a_solver_alone_reproduces_its_recorded_answer_bit_for_bit(recording, solver, tmp_path):
    result = replay(solver, DATA / recording, tmp_path / "replay", "--tolerance", "0")
    assert result.returncode == 0 and "bit for bit" in result.stdout, (
        f"`./mpsfem replay {solver} tests/data/{recording}` (OMP_NUM_THREADS=1) no longer reproduces the recording:\n"
        f"{result.stdout}{result.stderr}\n{REGENERATE}")


@pytest.fixture
def fake_run(tmp_path):
    run = tmp_path / "run"
    shutil.copytree(DATA / "fake_plate_implicit", run)
    return run


def test_the_fluid_replay_names_the_window_where_a_changed_motion_starts_to_tell(fake_run, tmp_path):
    with h5py.File(fake_run / "interface.h5", "r+") as f:
        row = 60  # a point's velocity, 1 mm/s off in one substep
        f["fluid/advance/velocity"][row, 2, 1] += 1e-3  # point 2 carries load (3 is a dummy)
        window, iteration, substep = (int(f[f"fluid/advance/{k}"][row]) for k in ("window", "iter", "substep"))
    changed = replay("fluid", fake_run, tmp_path / "replay")
    assert changed.returncode == 1 and "DIFFERENT" in changed.stdout, changed.stdout + changed.stderr
    where = f"first differs in window {window} (pass {iteration + 1}, substep {substep},"
    assert where in changed.stdout, changed.stdout
    loose = replay("fluid", fake_run, tmp_path / "replay", "--tolerance", "1")  # a second replay into the same folder
    assert loose.returncode == 0 and "same to within the tolerance 1" in loose.stdout, loose.stdout + loose.stderr


def test_a_recording_without_the_fluid_advances_cannot_drive_the_fluid(fake_run, tmp_path):
    with h5py.File(fake_run / "interface.h5", "r+") as f:
        del f["fluid/advance/position"]
    refused = replay("fluid", fake_run, tmp_path / "replay")
    assert refused.returncode == 2 and "no fluid ADVANCEs recorded" in refused.stderr, refused.stderr


def test_the_fluid_replay_stops_where_the_fluid_cannot_take_a_step_that_the_run_took(fake_run, tmp_path):
    case_file = fake_run / "case.toml"  # the replay's fluid now fails window 2's first pass, which the run's took
    case = tomllib.loads(case_file.read_text())
    case["fluid"]["fake"]["fail_passes"] = [[2, 1]]
    write_case(case_file, case)
    stopped = replay("fluid", fake_run, tmp_path / "replay")
    assert stopped.returncode == 1, stopped.stdout + stopped.stderr
    assert "could not take window 2 (pass 1, substep 2," in stopped.stderr, stopped.stderr
    assert "before the replay stopped: same (bit for bit)" in stopped.stdout, stopped.stdout
