"""`mpsfem plot RUN` on the output of the stand-in fluid (fake_wave_fluid.py) in the plate case's geometry:
it writes every figure, and the average peak pressures per impact period are the pulses the stand-in put
there (alternating 1.2 and 0.8 times each probe's peak: mean 1.0, std 0.2 per probe, the ramp and the first
arrival skipped)."""

from __future__ import annotations

import csv
import math
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomli_w

from mpsfem_analysis.plot import impact_periods
from mpsfem_analysis.wave_analysis import PistonWave

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent


def test_plot_writes_the_figures_and_the_peak_pressures(tmp_path):
    with open(ROOT / "cases" / "plate_rigid_sh0.2.toml", "rb") as f:
        case = tomllib.load(f)
    case["fluid"] = {"solver": "external", "command": [sys.executable, str(HERE / "fake_wave_fluid.py")], "spacing": 0.05,
                     "fake_impact_peak": 2000.0, "fake_impact_start": 4.0}
    case["time"] = {"end": 14.0, "dt": 1e-3}
    case["run"] = {"name": "fake_plate"}
    file = tmp_path / "fake_plate.toml"
    file.write_bytes(tomli_w.dumps(case).encode())
    env = dict(os.environ)
    run = subprocess.run([sys.executable, "-m", "mpsfem_launch", "run", str(file), "--output", str(tmp_path / "run")],
                         capture_output=True, text=True, timeout=120, env=env)
    assert run.returncode == 0, run.stderr
    plot = subprocess.run([sys.executable, "-m", "mpsfem_launch", "plot", str(tmp_path / "run")],
                          capture_output=True, text=True, timeout=120, env=env)
    assert plot.returncode == 0, plot.stderr
    out = tmp_path / "run" / "plots"
    for name in ("pressure_histories.png", "peak_pressures.png", "snapshots.png", "gauges.png"):
        assert (out / name).stat().st_size > 10_000, name
    text = (out / "peak_pressures.csv").read_text()
    assert "no filtering" in text.splitlines()[0]
    rows = list(csv.DictReader(line for line in text.splitlines() if not line.startswith("#")))
    assert [r["probe"] for r in rows] == [f"p{i}" for i in range(1, 12)]
    # Periods start at t_r + x_lead / c_g + T (the ramp and the first full arrival skipped).
    wave = PistonWave(0.15, 1.2, 1.05, 2.0)
    start = wave.full_amplitude_from(3.5) + 1.2
    expected = math.floor((14.0 - start) / 1.2 - 1e-9)  # complete periods, the first cut at or after the start
    for i, r in enumerate(rows):
        count = int(r["count"])
        assert count in (expected - 1, expected)
        peak = 2000.0 * (1 + i / 10)
        # 100 Pa base; the factors alternate 1.2, 0.8: their mean is 1 within 0.2 / count.
        assert abs((float(r["mean_peak_Pa"]) - 100) / peak - 1) <= 0.2 / count + 0.01
        assert float(r["std_peak_Pa"]) == pytest.approx(0.2 * peak * math.sqrt(count / (count - 1)), rel=0.05)
    # The snapshots are picked around the largest pressure on p6 (after the start) and zoomed on the plate.
    explicit = subprocess.run([sys.executable, "-m", "mpsfem_launch", "plot", str(tmp_path / "run"), "--out",
                               str(tmp_path / "other"), "--times", "1,2"], capture_output=True, text=True, timeout=120, env=env)
    assert explicit.returncode == 0 and (tmp_path / "other" / "snapshots.png").exists()


def test_plot_of_a_coupled_run_draws_the_mid_body_displacement(tmp_path):
    from coupled_runs import demo_case, launch, write_case
    from mpsfem_analysis.plot import middle_node, read_body_displacements

    run = launch(write_case(tmp_path / "demo.toml", demo_case(time={"end": 0.2, "dt": 1e-3})), tmp_path / "demo")
    assert run.returncode == 0, run.stderr
    result = subprocess.run([sys.executable, "-m", "mpsfem_launch", "plot", str(tmp_path / "demo"), "--out",
                             str(tmp_path / "plots")], capture_output=True, text=True, timeout=120, env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "plots" / "displacement.png").stat().st_size > 10_000
    # The curve is that of the node nearest the middle of the 1 m plate, at every accepted window end.
    record = read_body_displacements(tmp_path / "demo" / "interface.h5")
    node = middle_node(record["nodes"], record["body"], 0)
    assert abs(record["nodes"][node, 0] - record["nodes"][:, 0].mean()) <= 0.005 + 1e-12
    assert len(record["t"]) == 41 and abs(record["t"][-1] - 0.2) < 1e-9  # t = 0, then 40 windows of 5 ms


def test_snapshots_draw_the_structure_displaced_at_the_nearest_window_magnified_by_a_power_of_ten():
    from mpsfem_analysis.plot import displaced_bodies

    nodes = np.column_stack([np.linspace(3.5, 4.5, 5), np.full(5, 1.125)])
    t = np.array([5.0, 5.002, 5.004])
    displacement = np.zeros((3, 5, 3))  # u, v and the beam's rotation
    displacement[1, 2, 1] = 0.004  # the middle node up 4 mm at 5.002 s
    displacement[2, 2, 1] = -0.001
    displacement[1, 2, 2] = 0.5  # a rotation [rad] is not a displacement
    record = {"t": t, "displacement": displacement, "nodes": nodes, "body": np.zeros(5, dtype=int)}
    lines, scale = displaced_bodies(record, [5.0021, 5.0039])
    assert scale == 10  # 0.05 m / 4 mm = 12.5, down to a power of ten
    np.testing.assert_allclose(lines[0][0][2], [4.0, 1.165])  # 1.125 + 10 * 0.004, the window at 5.002 s
    np.testing.assert_allclose(lines[1][0][2], [4.0, 1.115])  # the window at 5.004 s
    np.testing.assert_allclose(lines[1][0][0], nodes[0])


def test_impact_periods_of_two_runs_with_their_own_steps():
    # Two records of one pressure signal over the same span, sampled at different (adaptive) steps, give the periods
    # of either alone: the periods start half a period from the signal's peaks.
    wave = PistonWave(0.15, 1.2, 1.05)
    def signal(t):
        return np.maximum(np.cos(2 * math.pi * t / 1.2), 0.0) ** 8
    fine = np.arange(0.0, 13.0, 1e-3)
    coarse = np.cumsum(np.random.default_rng(5).uniform(0.8e-3, 2.0e-3, 12000))
    coarse = coarse[coarse < 13.0]
    a, b = np.column_stack([fine, signal(fine)]), np.column_stack([coarse, signal(coarse)])
    both, alone = impact_periods([a, b], wave, 3.5), impact_periods([a], wave, 3.5)
    assert len(both) >= 3 and len(both) == len(alone)
    np.testing.assert_allclose(np.array(both), np.array(alone), atol=1.2 / 50 + 1e-9)


def test_impact_periods_put_each_impact_in_the_middle_of_its_period():
    # A plate's probe: an impact, then suction (the record's lowest phase) right after it, dry for the rest. The
    # cuts fall half a period from the impacts, not at the suction that follows each.
    wave = PistonWave(0.15, 1.2, 1.05)
    t = np.arange(0.0, 20.0, 1e-3)
    phase = np.mod(t - 0.37, 1.2)
    p = np.where(phase < 0.02, 2000.0, 0.0) + np.where((phase >= 0.02) & (phase < 0.2), -800.0, 0.0)
    periods = impact_periods([np.column_stack([t, p])], wave, 3.5)
    assert len(periods) >= 8
    for t0, t1 in periods:
        impact = 0.37 + 1.2 * np.ceil((t0 - 0.37) / 1.2)  # the first impact at or after the cut
        assert impact < t1
        assert abs((impact + 0.01) - (t0 + 0.6)) <= 1.2 / 50 + 1e-9, (t0, impact)
