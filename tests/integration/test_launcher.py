"""The launcher's own behaviour: Ctrl-C stops every process and keeps the outputs."""

from __future__ import annotations

import json
import signal

from coupled_runs import demo_case, start, write_case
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
