"""The launcher's own behaviour: Ctrl-C stops every process and keeps the outputs."""

from __future__ import annotations

import json
import re
import resource
import signal
import subprocess
import sys
import time

from coupled_runs import demo_case, start, write_case
from mpsfem_launch.processes import Process, stop_all
from mpsfem_launch.run import _cause
from test_faults import alive, check_recording, finish, wait_for_windows


def test_ctrl_c_stops_every_process_and_keeps_the_outputs(tmp_path):
    output = tmp_path / "run"
    launcher = start(write_case(tmp_path / "case.toml", demo_case(time={"end": 600.0})), output)
    wait_for_windows(output)
    launcher.send_signal(signal.SIGINT)
    report = finish(launcher, within=15)
    assert launcher.returncode == 130
    assert "interrupted; stopped coupler, fluid, structure" in report, report
    for role, pid in json.loads((output / "pids.json").read_text()).items():
        assert not alive(pid), f"{role} is still running"
    check_recording(output)


def test_a_participant_the_coupler_aborted_is_not_named_as_the_cause(tmp_path):
    # The structure, aborted by the coupler, may exit a moment before the coupler that stopped the run.
    coupler = Process("coupler", ["sh", "-c", "sleep 0.5; echo 'window did not converge'; exit 3"], tmp_path / "c.log")
    aborted = Process("structure", ["sh", "-c", "echo 'aborted by the coupler: window did not converge'; exit 1"],
                      tmp_path / "s.log")
    failed = Process("fluid", ["sh", "-c", "echo 'pressure solve diverged'; exit 1"], tmp_path / "f.log")
    for p in (coupler, aborted, failed):
        p.popen.wait()
    stop_all([coupler, aborted, failed])
    assert _cause([coupler, aborted, failed], aborted) is coupler
    assert _cause([coupler, aborted, failed], failed) is failed


def test_a_finished_run_says_what_cpu_each_process_used(tmp_path):
    """Issue 30: the run summary gives each process's CPU seconds and the coupler's and the structure's share.
    The figures are the launcher's children's own accounting, so together they are at most the CPU that the
    launcher and its children used, as this test process sees it once the launcher has ended."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    case = write_case(tmp_path / "case.toml", demo_case(time={"end": 1.0}))
    done = subprocess.run([sys.executable, "-m", "mpsfem_launch", "run", str(case), "--output", str(tmp_path / "run")],
                          capture_output=True, text=True, timeout=120)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert done.returncode == 0, done.stderr
    line = re.search(r"cpu: coupler ([\d.]+) s, fluid ([\d.]+) s, structure ([\d.]+) s; "
                     r"the coupler and the structure ([\d.]+)% of it", done.stderr)
    assert line, done.stderr
    coupler, fluid, structure, share = (float(v) for v in line.groups())
    assert fluid > 0 and coupler > 0
    assert coupler + fluid + structure <= (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime) + 0.3
    # The share from the printed seconds, each rounded to 0.01 s.
    low = 100 * max(coupler + structure - 0.01, 0) / (coupler + fluid + structure + 0.005)
    high = 100 * (coupler + structure + 0.01) / max(coupler + fluid + structure - 0.015, 1e-9)
    assert low - 0.05 <= share <= high + 0.05


def test_a_stopped_process_ends_at_once_when_the_launcher_stops_it(tmp_path):
    """A participant that was stopped (SIGSTOP: the fault tests' "silent" case, a suspended job) and that handles
    SIGTERM, as the solvers do to leave their outputs readable, holds the SIGTERM until it runs again; the launcher
    lets it run, so it ends at the SIGTERM, not at the grace period's SIGKILL."""
    handles_term = ("import signal, sys, time\n"
                    "signal.signal(signal.SIGTERM, lambda *_: sys.exit(3))\n"
                    "print('ready', flush=True)\n"
                    "time.sleep(60)\n")
    stopped = Process("structure", [sys.executable, "-c", handles_term], tmp_path / "s.log")
    deadline = time.monotonic() + 30
    while "ready" not in stopped.tail and time.monotonic() < deadline:
        time.sleep(0.01)
    assert "ready" in stopped.tail
    stopped.popen.send_signal(signal.SIGSTOP)
    began = time.monotonic()
    stopped.stop(grace_s=5.0)
    assert time.monotonic() - began < 2.0
    assert stopped.popen.returncode == 3  # its own handler ran: not the SIGKILL
    stopped.finish_log()
