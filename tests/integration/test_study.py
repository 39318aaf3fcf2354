"""`mpsfem study coupling` on the demo: the figures it reports behave as the scheme says, and
a second call picks up the finished runs instead of running them again."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from coupled_runs import DEMO


def study(output):
    return subprocess.run([sys.executable, "-m", "mpsfem_launch", "study", "coupling", str(DEMO), "--k", "1,5",
                           "--output", str(output)], capture_output=True, text=True, timeout=300, env=dict(os.environ))


def rows(table: str) -> dict[int, list[str]]:
    out = {}
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if cells and cells[0].isdigit():
            out[int(cells[0])] = cells
    return out


def test_coupling_study_reports_the_trade_and_resumes(tmp_path):
    first = study(tmp_path)
    assert first.returncode == 0, first.stderr
    table = rows((tmp_path / "coupling_study.md").read_text())
    assert set(table) == {1, 5} and all(r[1] == "yes" for r in table.values())
    difference = {k: float(r[3]) for k, r in table.items()}
    jump = {k: float(r[4]) for k, r in table.items()}
    mismatch = {k: float(r[7]) for k, r in table.items()}
    assert difference[1] == 0.0 and 0.0 < difference[5] < 0.1  # both within 5% of the exact answer
    assert jump[5] > 10 * jump[1]  # the extrapolation error grows with the window
    assert mismatch[1] < 0.1 and mismatch[5] < 0.1  # the two sides see the same energy pass
    assert all(float(r[8]) == 1.0 for r in table.values())  # staggered: one pass per window
    assert all(abs(float(r[9]) - 2.0) < 1e-9 for r in table.values())  # both reached the demo's end
    assert (tmp_path / "coupling_study.png").stat().st_size > 10_000
    before = {k: json.loads((tmp_path / f"k{k}" / "done.json").read_text()) for k in (1, 5)}
    again = study(tmp_path)
    assert again.returncode == 0
    assert {k: json.loads((tmp_path / f"k{k}" / "done.json").read_text()) for k in (1, 5)} == before
    assert "running demo" not in again.stderr  # nothing ran again


def table_without_wall_times(folder) -> dict[int, list[str]]:
    # The wall time (column 2) depends on what else runs; every other figure is the runs' own.
    return {k: r[:2] + r[3:] for k, r in rows((folder / "coupling_study.md").read_text()).items()}


def test_the_same_study_on_a_local_dask_cluster_gives_the_same_table(tmp_path):
    serial = study(tmp_path / "serial")
    assert serial.returncode == 0, serial.stderr
    clustered = subprocess.run([sys.executable, "-m", "mpsfem_launch", "study", "coupling", str(DEMO), "--k", "1,5",
                                "--output", str(tmp_path / "cluster"), "--workers", "2"],
                               capture_output=True, text=True, timeout=300, env=dict(os.environ))
    assert clustered.returncode == 0, clustered.stderr
    assert "2 runs on 2 local workers" in clustered.stderr
    table = table_without_wall_times(tmp_path / "cluster")
    assert len(table) == 2 and table == table_without_wall_times(tmp_path / "serial")
    assert all((tmp_path / "cluster" / f"k{k}" / "launcher.log").exists() for k in (1, 5))


def test_runs_side_by_side_get_their_share_of_the_cores(tmp_path):
    from mpsfem_analysis.engine import run_one, threads_per_run

    cores = os.cpu_count() or 1
    assert threads_per_run(None, 2, {}) == max(1, cores // 2)
    assert threads_per_run(None, 4 * cores, {}) == 1
    assert threads_per_run(None, 2, {"OMP_NUM_THREADS": "3"}) is None  # the caller's choice stands
    assert threads_per_run("tcp://scheduler:8786", 2, {}) is None       # another machine's cores
    log = tmp_path / "run.log"
    echo = [sys.executable, "-c", "import os; print(os.environ['OMP_NUM_THREADS'])"]
    assert run_one(echo, str(log), 1)["exit"] == 0 and log.read_text().strip() == "1"
