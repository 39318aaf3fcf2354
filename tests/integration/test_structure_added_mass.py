"""The structure's added mass under implicit coupling (structure-fem/CASE.md): it steadies the passes
and drops out of the converged answer, because each structure ADVANCE carries the velocity the fluid
was driven with and the beam compensates with the acceleration that reaches it.

The case: a clamped-clamped fem-beam plate (structure-fem/tests/cases/clamped_plate_static.toml,
50 kg/m^2) under the fake fluid's constant pressure and an added mass of three times its own
(tests/fakes/fake_fluid.py), which makes the staggered scheme diverge. With and without the beam's
added mass the implicit runs must agree to the coupling tolerance. Plain fixed-point passes (constant
relaxation 1) diverge without it and converge with it. A replay of the run on its recording must reproduce it, and must not without the recorded
velocities (the lagged compensation M_a a_n then differs).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib

import h5py
import numpy as np
import pytest

from coupled_runs import ROOT, launch, open_recording, write_case

CASE = ROOT / "structure-fem" / "tests" / "cases" / "clamped_plate_static.toml"
FLUID_ADDED_MASS = 150.0  # kg/m^2: three times the plate's 1000 kg/m^3 x 0.05 m
TOLERANCE = 1e-8


def case_with(beam_added_mass: float | None, implicit: dict) -> dict:
    with open(CASE, "rb") as f:
        case = tomllib.load(f)
    case["time"]["end"] = 0.1
    case["coupling"].update({"scheme": "implicit", "implicit": {"tolerance": TOLERANCE, **implicit}})
    case["fluid"]["fake"]["added_mass"] = FLUID_ADDED_MASS
    if beam_added_mass is not None:
        case["bodies"][0]["beam"]["added_mass"] = beam_added_mass
    return case


def run(tmp_path, name: str, beam_added_mass: float | None, implicit: dict | None = None):
    return run_variant(tmp_path, name, case_with(beam_added_mass, implicit or {}))


def run_variant(tmp_path, name: str, case: dict):
    """Runs `case` into tmp_path/name/run; every window must converge. The run, its mid-span deflection, its passes."""
    out = tmp_path / name
    out.mkdir()
    result = launch(write_case(out / "case.toml", case), out / "run")
    assert result.returncode == 0, result.stderr
    with open_recording(out / "run") as f:
        midspan = f["structure/result/displacement"][:, 5, 1]
        passes = f["windows/iterations"][1:]
        change = f["windows/change"][1:]
    assert np.all(change <= TOLERANCE), "every window must converge"
    return out / "run", midspan, passes


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("added_mass")
    return {"plain": run(tmp, "plain", None), "stabilised": run(tmp, "stabilised", FLUID_ADDED_MASS)}


def test_the_added_mass_drops_out_of_the_converged_answer(runs):
    _, plain, _ = runs["plain"]
    _, stabilised, _ = runs["stabilised"]
    difference = np.max(np.abs(stabilised - plain)) / np.max(np.abs(plain))
    assert difference < 1e-5, difference


FIXED_POINT = {"acceleration": "constant", "relaxation": 1.0, "max_iterations": 30, "stop_unconverged": True}


def test_plain_fixed_point_passes_diverge_without_it(tmp_path):
    case = case_with(None, FIXED_POINT)
    result = launch(write_case(tmp_path / "case.toml", case), tmp_path / "run")
    assert result.returncode != 0 and "did not converge" in result.stderr, result.stderr


# Measured: 11-19 passes per window to 1e-8 (the beam's consistent added mass against the fake fluid's
# point masses leaves a contraction of about 0.3 per pass).
def test_plain_fixed_point_passes_converge_with_it(tmp_path):
    _, _, passes = run(tmp_path, "fixed_point", FLUID_ADDED_MASS, FIXED_POINT)
    assert passes.max() <= 25, passes


def replay(run_dir):
    return subprocess.run([sys.executable, "-m", "mpsfem_launch", "replay", "structure", str(run_dir)],
                          capture_output=True, text=True, timeout=60, env=dict(os.environ))


def test_a_replay_uses_the_recorded_velocities(runs):
    run_dir = runs["stabilised"][0]
    same = replay(run_dir)
    assert same.returncode == 0 and ": same" in same.stdout, same.stdout + same.stderr
    with h5py.File(run_dir / "interface.h5", "r+") as f:
        del f["structure/advance/velocity"]
    without = replay(run_dir)
    assert without.returncode == 1 and "DIFFERENT" in without.stdout, without.stdout + without.stderr
    assert "without recorded velocities" in without.stderr
