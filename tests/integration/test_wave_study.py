"""`mpsfem study waves` end to end: on a stand-in fluid whose gauges read a known wave (fake_wave_fluid.py:
height, delay and reflection set by the case) the table reports that height error, phase error, period and
reflection coefficient, and a second call runs nothing again; on the real MPS fluid (validation) a very
coarse 3 m tank gives a row with a finite height error."""

from __future__ import annotations

import cmath
import csv
import json
import math
import os
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import h5py
import pytest
import tomli_w

from mpsfem_analysis.wave_analysis import wavenumber, wrap

HERE = Path(__file__).resolve().parent
T = 1.2


def tank_case(folder: Path, fluid: dict, end: float, ramp: float = 2.0) -> Path:
    case = {
        "run": {"name": "tiny_tank"},
        "fluid": {"spacing": 0.05, "output_every": 500, **fluid},
        "tank": {"width": 3.0, "height": 1.5},
        "water": {"blocks": [{"x": [0.0, 3.0], "y": [0.0, 1.05]}]},
        "wavemaker": {"type": "piston", "height": 0.15, "period": T, "ramp_periods": ramp},
        "sponge": {"length": 1.5, "damping": 10.0},
        "probes": [{"name": f"gauge_{x}", "type": "level", "x": x} for x in (1.0, 1.3)],
        "time": {"end": end, "dt": 2e-3},
    }
    file = folder / "tiny_tank.toml"
    file.write_bytes(tomli_w.dumps(case).encode())
    return file


def study(case: Path, output: Path, dt: str, end: float | None = None, timeout: float = 300, threads: int = 1):
    cmd = [sys.executable, "-m", "mpsfem_launch", "study", "waves", "--cases", str(case), "--dt", dt,
           "--gauge", "gauge_1.0", "--pair", "gauge_1.0,gauge_1.3", "--output", str(output)]
    if end is not None:
        cmd += ["--end", str(end)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=dict(os.environ, OMP_NUM_THREADS=str(threads)))


def table_rows(output: Path) -> list[dict]:
    with open(output / "wave_study.csv") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def test_snapshots_keep_the_case_interval_in_time_at_another_step(tmp_path):
    fake = {"solver": "external", "command": [sys.executable, str(HERE / "fake_wave_fluid.py")]}
    case = tank_case(tmp_path, fake, end=30.0)  # a snapshot every 500 steps of 2e-3 s: 1 s
    done = study(case, tmp_path / "study", "0.004,adaptive:0.0005", end=1.0)  # too short for a row: exit 1
    assert "table and plot in" in done.stderr, done.stderr
    every = {}
    for folder in ("tiny_tank-dt0.004", "tiny_tank-adaptive0.0005"):
        with open(tmp_path / "study" / folder / "case.toml", "rb") as f:
            every[folder] = tomllib.load(f)["fluid"]["output_every"]
    assert every == {"tiny_tank-dt0.004": 250, "tiny_tank-adaptive0.0005": 2000}


def test_wave_study_reports_a_known_wave_and_resumes(tmp_path):
    fake = {"solver": "external", "command": [sys.executable, str(HERE / "fake_wave_fluid.py")],
            "fake_height_factor": 0.9, "fake_delay": 0.05, "fake_reflection": 0.2}
    case = tank_case(tmp_path, fake, end=30.0)
    first = study(case, tmp_path / "study", "fixed,adaptive", end=12.0)
    assert first.returncode == 0, first.stderr
    rows = {r["dt_setting"]: r for r in table_rows(tmp_path / "study")}
    assert set(rows) == {"dt0.002", "adaptive"}
    # What the gauge at x = 1 m reads: the incident 0.9 H/2 cos(k x - w (t - 0.05)) plus the reflected
    # 0.2 * 0.9 H/2 cos(k x + w t + 0.7), i.e. Re{C e^{i w t}} with C as below (conventions: wave_analysis.py).
    w, x, h = 2 * math.pi / T, 1.0, 0.15
    k = wavenumber(T, 1.05)
    c = 0.9 * h / 2 * (cmath.exp(-1j * (k * x + w * 0.05)) + 0.2 * cmath.exp(1j * (k * x + 0.7)))
    height_error = 100 * (2 * abs(c) - h) / h
    phase_error = math.degrees(wrap(-cmath.phase(c) - k * x))
    assert abs(height_error + 10) > 5 and abs(phase_error - math.degrees(w * 0.05)) > 2  # the reflection shows
    for r in rows.values():
        assert r["completed"] == "True" and int(r["particles"]) == 1234
        assert float(r["simulated_s"]) == pytest.approx(12.0, abs=2e-3)
        assert float(r["height_error_pct"]) == pytest.approx(height_error, abs=0.05)
        assert float(r["phase_error_deg"]) == pytest.approx(phase_error, abs=0.1)
        assert float(r["incident_height_m"]) == pytest.approx(0.9 * h, rel=1e-3)  # the separation's incident wave
        assert float(r["period_s"]) == pytest.approx(T, rel=1e-3)
        assert float(r["reflection"]) == pytest.approx(0.2, abs=1e-3)
        assert int(r["periods"]) >= 5
    assert int(rows["adaptive"]["steps"]) != int(rows["dt0.002"]["steps"])
    assert "adaptive_time_step = true" in (tmp_path / "study" / "tiny_tank-adaptive" / "case.toml").read_text()
    assert "adaptive_time_step = false" in (tmp_path / "study" / "tiny_tank-dt0.002" / "case.toml").read_text()
    assert (tmp_path / "study" / "wave_study.png").stat().st_size > 10_000
    assert "| tiny_tank | 0.05 | adaptive |" in (tmp_path / "study" / "wave_study.md").read_text()
    before = {s: (tmp_path / "study" / f"tiny_tank-{s}" / "done.json").read_text() for s in rows}
    again = study(case, tmp_path / "study", "fixed,adaptive", end=12.0)
    assert again.returncode == 0
    assert "running tiny_tank" not in again.stderr  # nothing ran again
    assert {s: (tmp_path / "study" / f"tiny_tank-{s}" / "done.json").read_text() for s in rows} == before
    # A longer record runs again; a shorter one is analysed on the existing record cut at the new end.
    shorter = study(case, tmp_path / "study", "fixed", end=10.0)
    assert shorter.returncode == 0 and "running tiny_tank" not in shorter.stderr
    rows = {r["dt_setting"]: r for r in table_rows(tmp_path / "study")}
    assert float(rows["dt0.002"]["simulated_s"]) == pytest.approx(10.0, abs=2e-3)
    # The table still holds the run this invocation did not ask for, at the end it was run to.
    assert float(rows["adaptive"]["simulated_s"]) == pytest.approx(12.0, abs=2e-3)
    longer = study(case, tmp_path / "study", "fixed", end=13.0, threads=2)
    assert longer.returncode == 0 and "running tiny_tank" in longer.stderr
    # ... and goes on from the last snapshot, its wall time counted over the span each invocation ran.
    folder = tmp_path / "study" / "tiny_tank-dt0.002"
    with h5py.File(folder / "run" / "fluid.h5", "r") as f:
        assert bool(f.attrs["resumed"])
    timing = json.loads((folder / "timing.json").read_text())
    assert [t["from_s"] for t in timing] == [0.0, pytest.approx(12.0, abs=1e-9)]
    assert timing[1]["to_s"] == pytest.approx(13.0, abs=2e-3)
    row = next(r for r in table_rows(tmp_path / "study") if r["dt_setting"] == "dt0.002")
    wall = sum(t["wall_s"] for t in timing)
    assert float(row["wall_per_simulated_s"]) == pytest.approx(wall / 13.0, rel=1e-3)
    assert [t["threads"] for t in timing] == [1, 2] and row["threads"] == "1+2"  # each piece's threads, told apart
    # An invocation stopped from outside (exit 130) is gone on with; one that failed by itself is final.
    (folder / "done.json").write_text(json.dumps({**json.loads((folder / "done.json").read_text()), "exit": 130, "end": 14.0}))
    interrupted = study(case, tmp_path / "study", "fixed", end=14.0)
    assert interrupted.returncode == 0 and "running tiny_tank" in interrupted.stderr
    (folder / "done.json").write_text(json.dumps({**json.loads((folder / "done.json").read_text()), "exit": 3, "end": 15.0}))
    failed = study(case, tmp_path / "study", "fixed", end=15.0)
    assert "running tiny_tank" not in failed.stderr


def test_an_interrupted_study_stops_and_leaves_the_next_runs_for_later(tmp_path):
    case = tank_case(tmp_path, {"solver": "external", "command": [sys.executable, str(HERE / "fake_wave_fluid.py")]}, 5.0)
    cmd = [sys.executable, "-m", "mpsfem_launch", "study", "waves", "--cases", str(case), "--dt", "fixed,adaptive",
           "--end", "2000", "--gauge", "gauge_1.0", "--pair", "gauge_1.0,gauge_1.3", "--output", str(tmp_path / "study")]
    launcher = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    first = tmp_path / "study" / "tiny_tank-dt0.002" / "run" / "fluid.h5"
    deadline = time.monotonic() + 60
    while not first.exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(0.5)
    launcher.terminate()
    _, stderr = launcher.communicate(timeout=60)
    assert launcher.returncode == 130, stderr
    assert "study: interrupted" in stderr
    assert not (tmp_path / "study" / "tiny_tank-adaptive").exists(), "the next run started after the interruption"
    assert json.loads((tmp_path / "study" / "tiny_tank-dt0.002" / "done.json").read_text())["exit"] == 130


def test_wave_study_rejects_a_bad_dt_setting(tmp_path):
    case = tank_case(tmp_path, {"solver": "external", "command": [sys.executable, str(HERE / "fake_wave_fluid.py")]}, 5.0)
    with pytest.raises(ValueError, match="--dt"):
        from mpsfem_analysis.wave_study import parse_dt
        parse_dt("fast", 2e-3)
    assert study(case, tmp_path / "s", "-1").returncode != 0


@pytest.mark.validation
@pytest.mark.benchmark(name="wave study, MPS fluid", figure="the tiny tank's row: height and phase error",
                       target="one row of 1,260 particles; finite errors where it completed")
def test_wave_study_on_the_mps_fluid_in_a_tiny_tank(tmp_path, measured):
    # l0 = 0.05 m, 3 m tank, ramp of one period, 4.2 s: one steady period at the 1 m gauge. About 50-80 s.
    case = tank_case(tmp_path, {"solver": "mps"}, end=4.2, ramp=1.0)
    started = time.monotonic()
    result = study(case, tmp_path / "study", "adaptive", timeout=600)
    rows = table_rows(tmp_path / "study")
    assert len(rows) == 1, result.stderr
    r = rows[0]
    print(f"tiny tank study: {time.monotonic() - started:.0f} s; {r}")
    measured(f"completed {r['completed']}, height {r['height_error_pct']}%, phase {r['phase_error_deg']} deg")
    assert r["dt_setting"] == "adaptive" and int(r["particles"]) == 1260
    if r["completed"] == "True":
        assert math.isfinite(float(r["height_error_pct"])) and math.isfinite(float(r["phase_error_deg"]))
