"""`mpsfem bench waves`: every time-step setting of a wave study resumed from one state per spacing for a span
of simulated time. The figures it times are not asserted (speed is not tested); what is: which state and which
settings it takes, that each run covers the span at its own step, and that the study's table carries the result."""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys

import pytest

from test_wave_study import HERE, study, table_rows, tank_case


def bench(study_folder, *args, timeout=300):
    cmd = [sys.executable, "-m", "mpsfem_launch", "bench", "waves", "--study", str(study_folder), "--threads", "1", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=dict(os.environ, OMP_NUM_THREADS="1"))


def costs(study_folder):
    return {r["setting"]: r for r in json.loads((study_folder / "wave_cost.json").read_text())["runs"]}


def test_bench_takes_the_nearest_state_and_every_setting_and_the_table_shows_it(tmp_path):
    fake = {"solver": "external", "command": [sys.executable, str(HERE / "fake_wave_fluid.py")]}
    case = tank_case(tmp_path, fake, end=30.0)
    assert study(case, tmp_path / "study", "fixed,adaptive:0.001", end=12.0).returncode == 0
    done = bench(tmp_path / "study", "--at", "7.3", "--span", "0.2")
    assert done.returncode == 0, done.stderr
    rows = costs(tmp_path / "study")
    assert set(rows) == {"dt0.002", "adaptive0.001"}
    for r in rows.values():
        assert r["case"] == "tiny_tank" and r["threads"] == 1 and r["exit"] == 0
        assert r["from_s"] == pytest.approx(7.5)  # the fake's snapshots are 0.5 s apart: 7.5 is nearest 7.3
        assert r["wall_per_simulated_s"] > 0 and math.isfinite(r["ms_per_step"])
    assert rows["dt0.002"]["steps"] == 100  # 0.2 s at 2e-3 s
    assert rows["adaptive0.001"]["steps"] == pytest.approx(0.2 / 0.00075, abs=1.5)  # the fake's 1e-3, 5e-4, ...
    assert not (tmp_path / "study" / "bench").exists()  # its runs are removed
    with open(tmp_path / "study" / "waves.csv") as f:  # issue 30's table, one row per setting and thread count
        written = {r["dt_setting"]: r for r in csv.DictReader(f)}
    assert list(next(iter(written.values()))) == ["spacing", "dt_setting", "particles", "threads", "ms_per_step",
                                                  "wall_s_per_sim_s", "ppe_iterations", "date"]
    assert set(written) == set(rows)
    for setting, r in rows.items():
        assert float(written[setting]["ms_per_step"]) == pytest.approx(r["ms_per_step"], abs=0.051)
        assert float(written[setting]["wall_s_per_sim_s"]) == pytest.approx(r["wall_per_simulated_s"], abs=0.051)
        assert written[setting]["threads"] == "1" and float(written[setting]["spacing"]) == r["spacing"]
    again = study(case, tmp_path / "study", "fixed,adaptive:0.001", end=12.0)
    assert again.returncode == 0 and "running tiny_tank" not in again.stderr
    table = {r["dt_setting"]: r for r in table_rows(tmp_path / "study")}
    for setting, r in rows.items():
        assert float(table[setting]["bench_wall_per_simulated_s"]) == pytest.approx(r["wall_per_simulated_s"], rel=1e-5)
    assert "| benchmark |" in (tmp_path / "study" / "wave_study.md").read_text()


def test_the_state_a_bench_started_from_is_kept_and_packed_and_used_again(tmp_path):
    fake = {"solver": "external", "command": [sys.executable, str(HERE / "fake_wave_fluid.py")]}
    case = tank_case(tmp_path, fake, end=30.0)
    assert study(case, tmp_path / "study", "fixed", end=3.0).returncode == 0
    assert bench(tmp_path / "study", "--at", "2.3", "--span", "0.1").returncode == 0
    kept = list((tmp_path / "study" / "states" / "tiny_tank" / "snapshots").glob("step_*.h5"))
    assert len(kept) == 1
    # A finished run's pack keeps none of its snapshots: the kept state is all a bench on the pack can start from,
    # whatever --at asks.
    packed = subprocess.run([sys.executable, "-m", "mpsfem_launch", "pack", str(tmp_path / "study"), str(tmp_path / "packed")],
                            capture_output=True, text=True, timeout=120)
    assert packed.returncode == 0, packed.stderr
    assert not list((tmp_path / "packed").glob("*/run/snapshots/*.h5"))
    assert [p.name for p in (tmp_path / "packed" / "states" / "tiny_tank" / "snapshots").glob("*.h5")] == [kept[0].name]
    assert (tmp_path / "packed" / "wave_cost.json").exists()
    again = bench(tmp_path / "packed", "--at", "0.7", "--span", "0.1")
    assert again.returncode == 0, again.stderr
    assert costs(tmp_path / "packed")["dt0.002"]["from_s"] == pytest.approx(2.5)


def test_a_missing_state_is_made_by_running_the_case_to_the_requested_time(tmp_path):
    fake = {"solver": "external", "command": [sys.executable, str(HERE / "fake_wave_fluid.py")]}
    case = tank_case(tmp_path, fake, end=30.0)
    assert study(case, tmp_path / "study", "fixed", end=3.0).returncode == 0
    for snapshot in (tmp_path / "study").glob("*/run/snapshots/*.h5"):  # as in a study kept in git
        snapshot.unlink()
    done = bench(tmp_path / "study", "--at", "2.0", "--span", "0.1")
    assert done.returncode == 0, done.stderr
    assert "making one, running it with dt0.002 from t = 0 to 2 s (expected about" in done.stderr
    kept = tmp_path / "study" / "states" / "tiny_tank"
    assert [p.name for p in (kept / "snapshots").glob("*.h5")] == ["step_004000.h5"]  # the fake's snapshot at 2.0 s
    assert not (kept / "making").exists()
    assert costs(tmp_path / "study")["dt0.002"]["from_s"] == pytest.approx(2.0)
    again = bench(tmp_path / "study", "--at", "2.0", "--span", "0.1")
    assert again.returncode == 0 and "making one" not in again.stderr


def test_bench_on_the_mps_fluid_resumes_each_setting_at_its_own_step(tmp_path):
    # l0 = 0.05 m, 1,260 particles; snapshots every 0.2 s of the case's 2e-3 s step; a few seconds in all.
    case = tank_case(tmp_path, {"solver": "mps", "output_every": 100}, end=0.4)
    study(case, tmp_path / "study", "fixed,0.004")  # too short for a table row; its snapshots are what is used
    done = bench(tmp_path / "study", "--at", "0.4", "--span", "0.1")
    assert done.returncode == 0, done.stderr
    rows = costs(tmp_path / "study")
    assert {s: (r["from_s"], r["steps"]) for s, r in rows.items()} == {
        "dt0.002": (pytest.approx(0.4), 50), "dt0.004": (pytest.approx(0.4), 25)}
    assert all(r["ppe_iterations"] >= 1 for r in rows.values())


def test_bench_without_a_study_says_so(tmp_path):
    done = bench(tmp_path / "nothing")
    assert done.returncode == 2 and "no study runs" in done.stderr


def test_kept_states_alone_are_benchmarked_with_the_study_cases_and_settings(tmp_path):
    import h5py
    from mpsfem_analysis.wave_cost import _kept_states_only

    snapshot = tmp_path / "states" / "wave_tank_dx0.01" / "snapshots" / "step_055000.h5"
    snapshot.parent.mkdir(parents=True)
    with h5py.File(snapshot, "w") as f:
        f.attrs["time"] = 11.0
        for name in ("position", "velocity", "pressure", "kind", "id"):
            f[name] = [0.0]
    runs, settings = _kept_states_only(tmp_path)
    assert list(runs) == ["wave_tank_dx0.01"]
    assert runs["wave_tank_dx0.01"][0][2]["fluid"]["spacing"] == 0.01  # the case file's scene
    assert settings == [("dt0.0002", False, 2e-4), ("adaptive0.001", True, 1e-3)]
    assert _kept_states_only(tmp_path / "empty") == ({}, settings)
