"""`./mpsfem run CASE --set section.key=value`: a run of a variant of a case, written to OUTPUT/case.toml.

The variant must be what runs (the schedule and the answer change with it), the case file itself must stay as
it was, and a bad override must be named before anything runs."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tomllib

import numpy as np
import pytest

from coupled_runs import DEMO, forced_oscillator, open_recording


def run_demo(output, *overrides, timeout=60):
    flags = [f for o in overrides for f in ("--set", o)]
    out = ["--output", str(output)] if output else []
    return subprocess.run([sys.executable, "-m", "mpsfem_launch", "run", str(DEMO), *out, *flags],
                          capture_output=True, text=True, timeout=timeout, env=dict(os.environ))


def test_the_variant_is_what_runs(tmp_path):
    before = DEMO.read_bytes()
    result = run_demo(tmp_path / "run", "time.end=0.5", "coupling.substeps=10", "structure.sdof.mass=20.0")
    assert result.returncode == 0, result.stderr
    assert DEMO.read_bytes() == before
    with open(tmp_path / "run" / "case.toml", "rb") as f:
        variant = tomllib.load(f)
    assert (variant["time"]["end"], variant["coupling"]["substeps"], variant["structure"]["sdof"]["mass"]) == (0.5, 10, 20.0)
    with open_recording(tmp_path / "run") as f:
        tick = f["structure/result/tick"][()]
        heave = f["structure/result/displacement"][:, 0, 1]
    # 0.5 s in windows of 10 substeps of 1 ms: 50 windows and the initial state.
    np.testing.assert_array_equal(tick, np.arange(51) * 10_000_000)
    # The heave follows the exact answer for the doubled mass (the demo's own mass gives a different curve).
    with open(DEMO, "rb") as f:
        demo = tomllib.load(f)
    fake, sdof = demo["fluid"]["fake"], demo["structure"]["sdof"]

    def exact(mass):
        c = 2.0 * sdof["damping_ratio"] * math.sqrt(sdof["stiffness"] * mass)
        return forced_oscillator(tick * 1e-9, mass, c, sdof["stiffness"] + fake["stiffness"], fake["p0"],
                                 2.0 * math.pi * fake["frequency"])

    error = lambda mass: np.max(np.abs(heave - exact(mass))) / np.max(np.abs(exact(mass)))
    # Measured: 2.5% of the amplitude from the mass-20 answer, 24% from the demo's own mass-10 one.
    assert error(20.0) < 0.05, f"{error(20.0):.3f} of the amplitude from the mass-20 answer"
    assert error(sdof["mass"]) > 0.15, "the heave matches the demo's own mass: the override did not reach the structure"


@pytest.mark.parametrize("override,expected", [
    ("time.end", "--set time.end: expected section.key=value, e.g. fluid.spacing=0.015"),
    ("end=1", "--set end=1: expected section.key=value"),
    ("bodies.1.flexible=false", "--set bodies.1.flexible=false: bodies.1: the case has 1 entries there (index from 0)"),
    ("time.end.x=1", "--set time.end.x=1: time.end: is a value, not a table"),
])
def test_a_bad_override_is_named(tmp_path, override, expected):
    result = run_demo(tmp_path / "run", override)
    assert result.returncode == 2
    assert expected in result.stderr, result.stderr
    assert not (tmp_path / "run" / "interface.h5").exists()


def test_a_misspelt_key_is_named_by_the_reader(tmp_path):
    result = run_demo(tmp_path / "run", "coupling.substep=5")
    assert result.returncode != 0
    assert f"{tmp_path / 'run' / 'case.toml'}: coupling.substep: unknown key" in result.stderr, result.stderr


def test_a_variant_needs_its_own_folder():
    result = run_demo(None, "time.end=0.1")
    assert result.returncode == 2
    assert "--set makes a variant of the case: name its output folder with --output" in result.stderr
