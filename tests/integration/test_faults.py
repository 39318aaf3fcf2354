"""Fault tests: a participant killed, stopped, hung or babbling. Each time the others
stop within the liveness timeout with a line that says who failed and why, every
process exits non-zero, and the recording is readable up to the last completed window."""

from __future__ import annotations

import json
import os
import signal
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from coupled_runs import demo_case, open_recording, start, write_case

SILENCE = 1.5  # s: short, so the tests are quick
LONG = {"end": 600.0}  # longer than any test waits: the run only ends by the fault


def fault_case(tmp_path: Path, **fake) -> Path:
    case = demo_case(
        time=LONG,
        coupling={"heartbeat": 0.1, "silence_timeout": SILENCE, "step_timeout": 2.0},
        fluid={"fake": fake},
    )
    return write_case(tmp_path / "case.toml", case)


def wait_for_windows(output: Path, count: int = 20, timeout: float = 30.0) -> dict[str, int]:
    """Waits until the run has completed `count` windows; returns the processes' pids."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            with open_recording(output) as f:
                if f["windows/tick"].shape[0] >= count:
                    return json.loads((output / "pids.json").read_text())
        except (OSError, KeyError):
            pass
        time.sleep(0.1)
    raise AssertionError("the run did not get going")


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie has ended
        return f.read().split()[2] != "Z"


def finish(launcher, within: float) -> str:
    try:
        output, _ = launcher.communicate(timeout=within)
    except Exception:
        launcher.kill()
        raise AssertionError("the run did not stop in time")
    return output


def check_recording(output: Path) -> None:
    """Every completed window's rows are all there and hold finite numbers. The file opens
    without SWMR mode too: the launcher cleared the dead writer's flag."""
    with h5py.File(output / "interface.h5", "r") as f:
        windows = f["windows/tick"].shape[0]
        assert windows >= 2
        assert f["structure/result/displacement"].shape[0] >= windows
        assert f["structure/advance/force"].shape[0] >= windows - 1
        assert f["fluid/result/pressure"].shape[0] >= (windows - 1) * 5
        assert np.all(np.isfinite(f["structure/result/displacement"][:windows]))


@pytest.mark.parametrize("victim,sig,verdict", [
    ("fluid", signal.SIGKILL, "fluid failed: disconnected"),
    ("structure", signal.SIGKILL, "structure failed: disconnected"),
    ("fluid", signal.SIGSTOP, f"fluid failed: silent for {SILENCE:.1f} s"),
    ("structure", signal.SIGSTOP, f"structure failed: silent for {SILENCE:.1f} s"),
    ("coupler", signal.SIGKILL, f"coupler silent for {SILENCE:.1f} s"),
    ("coupler", signal.SIGSTOP, f"coupler silent for {SILENCE:.1f} s"),
])
def test_a_killed_or_stopped_participant_stops_the_run(tmp_path, victim, sig, verdict):
    output = tmp_path / "run"
    launcher = start(fault_case(tmp_path), output)
    pids = wait_for_windows(output)
    os.kill(pids[victim], sig)
    hit = time.monotonic()
    report = finish(launcher, within=SILENCE + 15)
    assert time.monotonic() - hit < SILENCE + 6, "the others took too long to notice"
    assert launcher.returncode != 0
    assert verdict in report, report
    for role, pid in pids.items():
        assert not alive(pid), f"{role} is still running"
    logs = {p.stem: p.read_text() for p in (output / "logs").glob("*.log")}
    survivors = [r for r in ("coupler", "fluid", "structure") if r != victim]
    for role in survivors:  # each says why it stopped
        assert f"{role}:" in logs[role], logs[role]
    check_recording(output)


# The coupler notices a lost participant within milliseconds and exits 3, often before the launcher's next look
# (every 50 ms), so the coupler used to be named as the cause in most tries; repeated so that the race shows.
@pytest.mark.parametrize("attempt", range(4))
def test_the_killed_structure_is_named_as_the_cause_not_the_coupler_that_reacted(tmp_path, attempt):
    output = tmp_path / "run"
    launcher = start(fault_case(tmp_path), output)
    pids = wait_for_windows(output)
    os.kill(pids["structure"], signal.SIGKILL)
    report = finish(launcher, within=SILENCE + 15)
    assert launcher.returncode != 0
    assert "run failed: structure (fake-sdof) was killed by SIGKILL" in report, report


@pytest.mark.parametrize("fault,verdict", [
    ({"malformed_at_step": 40}, "fluid failed: malformed message: message: not msgpack"),
    ({"hang_at_step": 40}, "fluid failed: alive but gave no answer within the step timeout of 2.0 s"),
], ids=["malformed", "hung"])
def test_a_malformed_or_hung_participant_stops_the_run(tmp_path, fault, verdict):
    output = tmp_path / "run"
    launcher = start(fault_case(tmp_path, **fault), output)
    report = finish(launcher, within=30)
    assert launcher.returncode != 0
    assert verdict in report, report
    logs = {p.stem: p.read_text() for p in (output / "logs").glob("*.log")}
    assert "aborted by the coupler" in logs["structure"]
    check_recording(output)


# BYE goes to both solvers at once; one that answers and closes at once must not be taken for lost while the
# coupler waits for the other's answer (it used to be sent heartbeats, which failed as "disconnected").
def test_a_solver_that_closes_after_bye_while_the_other_finishes_is_no_fault(tmp_path):
    case = demo_case(time={"end": 0.2}, coupling={"heartbeat": 0.1, "silence_timeout": SILENCE},
                     fluid={"fake": {"finish_delay": 1.0}})
    run = start(write_case(tmp_path / "case.toml", case), tmp_path / "run")
    output, _ = run.communicate(timeout=60)
    assert run.returncode == 0, output
