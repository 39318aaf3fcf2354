"""The launcher's own behaviour: Ctrl-C stops every process and keeps the outputs."""

from __future__ import annotations

import json
import signal

from coupled_runs import demo_case, start, write_case
from mpsfem_launch.processes import Process, stop_all
from mpsfem_launch.run import _cause
from test_faults import alive, check_recording, finish, wait_for_windows


def test_ctrl_c_stops_every_process_and_keeps_the_outputs(tmp_path):
    output = tmp_path / "run"
    launcher = start(write_case(tmp_path / "case.toml", demo_case(time={"end": 600.0})), output)
    pids = wait_for_windows(output)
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
