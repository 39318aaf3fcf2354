"""`mpsfem study stability` (issue 33): each run of the map ends as stable, stopped by a named guard (with the
guard's own message) or diverged, and a second call keeps the finished runs."""

from __future__ import annotations

import csv
import math
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import tomli_w

from mpsfem_analysis.stability_study import BASE_CASE, classify

END = 0.002  # s: 40 fluid steps of the gate, enough to start the coupling and to trip a guard


def study(output: Path, case: Path, *extra: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "mpsfem_launch", "study", "stability", str(case), "--densities", "1100",
               "--k", "10", "--schemes", "iqn-ils", "--stiffness", "", "--end", str(END), "--output", str(output),
               *extra]
    return subprocess.run(command, capture_output=True, text=True, timeout=600, env=dict(os.environ))


def rows(output: Path) -> list[dict]:
    with open(output / "map.csv") as f:
        return list(csv.DictReader(f))


def test_a_run_that_reaches_the_end_is_stable_and_is_not_run_again(tmp_path):
    first = study(tmp_path, BASE_CASE)
    assert first.returncode == 0, first.stderr
    table = rows(tmp_path)
    assert len(table) == 1
    row = table[0]
    assert row["outcome"] == "stable" and row["guard"] == ""
    assert abs(float(row["reached_s"]) - END) < 1e-9
    assert float(row["passes"]) >= 1.0 and row["scheme"] == "iqn-ils" and row["k"] == "10"
    done = tmp_path / row["name"] / "done.json"
    stamp = done.stat().st_mtime_ns
    second = study(tmp_path, BASE_CASE)
    assert second.returncode == 0, second.stderr
    assert done.stat().st_mtime_ns == stamp and "0 to run" in second.stderr


def test_a_run_a_guard_stops_names_the_guard_and_its_message(tmp_path):
    with open(BASE_CASE, "rb") as f:
        case = tomllib.load(f)
    case["fluid"]["max_speed"] = 0.05  # m/s: the falling column is faster within a few steps
    slow = tmp_path / "gate_max_speed.toml"
    slow.write_bytes(tomli_w.dumps(case).encode())
    result = study(tmp_path / "study", slow)
    assert result.returncode == 0, result.stderr
    (row,) = rows(tmp_path / "study")
    assert row["guard"] == "max_speed"
    assert row["outcome"].startswith("stopped by guard max_speed at ")
    assert "above the safe speed 0.05 m/s" in row["detail"]
    assert float(row["reached_s"]) < END


def test_the_outcome_of_a_run_that_stopped_without_a_guard_is_diverged():
    log = "mpsfem: run failed: structure was killed by SIGSEGV\n  coupler   exit 3   coupler: structure failed: disconnected\n"
    outcome, guard, detail = classify(1, log, 0.0125, 0.1)
    assert outcome == "diverged at 0.0125 s" and guard == ""
    assert "killed by SIGSEGV" in detail
    assert classify(0, "", 0.1, 0.1)[0] == "stable"
    assert classify(0, "", 0.05, 0.1)[0] == "diverged at 0.05 s"  # a run that ended early is not stable


def test_the_fluid_grid_sets_the_height_from_the_steepness_and_the_step_as_named():
    from mpsfem_analysis.stability_study import FLUID_CASE, FluidVariant, fluid_grid, fluid_variant_case
    from mpsfem_analysis.wave_analysis import wave_from_case

    with open(FLUID_CASE, "rb") as f:
        case = tomllib.load(f)
    wavelength = wave_from_case(case).wavelength
    # Linear dispersion solved here on its own: omega^2 = g k tanh(k h), T = 1.2 s, h = 1.05 m.
    omega, g, h = 2 * math.pi / case["wavemaker"]["period"], 9.81, 1.05
    k = omega**2 / g
    for _ in range(100):
        k = omega**2 / (g * math.tanh(k * h))
    assert abs(wavelength - 2 * math.pi / k) < 1e-3 * wavelength
    variants = fluid_grid()
    assert len({v.name for v in variants}) == len(variants) == 7
    breaking = fluid_variant_case(case, FluidVariant(0.13, None), wavelength, 0.03, 4.0)
    assert abs(breaking["wavemaker"]["height"] - 0.13 * wavelength) < 1e-12
    assert breaking["fluid"]["adaptive_time_step"] is True and breaking["fluid"]["spacing"] == 0.03
    fixed = fluid_variant_case(case, FluidVariant(0.07, 8e-3), wavelength, 0.03, 4.0)
    assert fixed["fluid"]["adaptive_time_step"] is False and fixed["time"]["dt"] == 8e-3 and fixed["time"]["end"] == 4.0


def test_the_clearance_rows_move_the_plate_and_its_probes_onto_and_into_the_still_water(tmp_path):
    from mpsfem_analysis.stability_clearance import CLEARANCE_CASE, clearance_case, still_water_level

    with open(CLEARANCE_CASE, "rb") as f:
        case = tomllib.load(f)
    level = still_water_level(case)
    for clearance in (0.015, 0.0, -0.02):
        moved = clearance_case(case, clearance, None)
        (plate,) = [b for b in moved["bodies"] if b["flexible"]]
        underside = plate["start"][1] - plate["thickness"] / 2
        assert abs(underside - (level + clearance)) < 1e-12 and plate["end"][1] == plate["start"][1]
        under = [p for p in moved["probes"] if p["type"] == "pressure"]
        assert len(under) == 3 and all(abs(p["at"][1] - underside) < 1e-12 for p in under)
        assert [p["x"] for p in moved["probes"] if p["type"] == "level"] == [1.0]  # the gauge stays


def test_a_partly_submerged_plate_runs_and_is_tabulated(tmp_path):
    command = [sys.executable, "-m", "mpsfem_launch", "study", "stability", "--grid", "clearance", "--end", "0.02",
               "--output", str(tmp_path)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=600, env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    with open(tmp_path / "clearance_map.csv") as f:
        table = list(csv.DictReader(f))
    assert [float(r["clearance_m"]) for r in table] == [0.015, 0.0, -0.01, -0.02]
    for row in table:  # 0.02 s: two windows of the coupling, the plate already in the water for the last two
        assert row["outcome"] == "stable", row
        assert abs(float(row["reached_s"]) - 0.02) < 1e-9 and float(row["passes"]) >= 1.0
