"""Benchmark 1, short and coarse: a 2 m water column on a clamped aluminium plate
(cases/hydrostatic_plate.toml at twice its spacing, 0.1 s). The column's added mass is 15 times
the plate's, so only the implicit scheme runs it. The time-averaged mid-span deflection after the
first ring-down must match the closed form of cases/reference/hydrostatic_plate/README.md:

    w_mid = -q L^4 / (384 D),  D = E h^3 / (12 (1 - nu^2)),  q = rho_f g H + rho_s g h.

Measured: -6.915e-5 m against -6.860e-5 m (+0.8%), 2.7 passes per window. A sign error in the
load, a wrong mapping (load on the wrong nodes, or only part of it) or a schedule that lags
the fluid by a window gives a wrong mean or no run at all.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from coupled_runs import ROOT, launch, open_recording, write_case

TOLERANCE = 0.03  # the 3%


def closed_form(case: dict) -> float:
    plate = case["bodies"][0]
    material = plate["material"]
    length, h = plate["end"][0] - plate["start"][0], plate["thickness"]
    water = case["water"]["blocks"][0]
    depth = water["y"][1] - water["y"][0]
    g = 9.81
    q = 1000.0 * g * depth + material["density"] * g * h
    rigidity = material["E"] * h**3 / (12.0 * (1.0 - material["nu"] ** 2))  # plane strain, as the case says
    assert plate["beam"]["plane"] == "strain"
    return -q * length**4 / (384.0 * rigidity)


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    with open(ROOT / "cases" / "hydrostatic_plate.toml", "rb") as f:
        case = tomllib.load(f)
    case["fluid"].update(spacing=0.025, output_every=200)
    case["time"].update(dt=5e-4, end=0.1)
    case["probes"][0]["at"] = [0.5, 0.0125]
    out = tmp_path_factory.mktemp("hydrostatic_plate")
    result = launch(write_case(out / "case.toml", case), out / "run", timeout=600)
    assert result.returncode == 0, result.stderr
    return case, out / "run"


def mid_span_deflection(run) -> np.ndarray:
    with open_recording(run) as f:
        nodes = f["structure/nodes/position"][()]
        deflection = f["structure/result/displacement"][:, :, 1]
    return deflection[:, int(np.argmin(np.abs(nodes[:, 0] - 0.5)))]


def test_the_opensees_structure_gives_the_same_mean_within_half_a_percent(coarse, tmp_path):
    """Issue 32: the same coarse run with [structure] solver = "opensees" (structure-opensees/). Measured at 0.05 s:
    3e-12 of the peak apart."""
    case, run = coarse
    variant = {**case, "structure": {**case["structure"], "solver": "opensees"}}
    result = launch(write_case(tmp_path / "case.toml", variant), tmp_path / "run", timeout=600)
    assert result.returncode == 0, result.stderr
    fem, opensees = mid_span_deflection(run), mid_span_deflection(tmp_path / "run")
    assert fem.shape == opensees.shape and len(fem) == 51  # the start and 50 windows of 2 ms
    means = [w[len(w) // 2:].mean() for w in (fem, opensees)]
    print(f"hydrostatic plate, coarse: mean mid-span deflection fem-beam {means[0]:.6e} m, opensees {means[1]:.6e} m")
    assert abs(means[1] / means[0] - 1.0) < 0.005


def test_mean_mid_span_deflection_matches_the_closed_form(coarse):
    case, run = coarse
    with open_recording(run) as f:
        nodes = f["structure/nodes/position"][()]
        deflection = f["structure/result/displacement"][:, :, 1]
    middle = int(np.argmin(np.abs(nodes[:, 0] - 0.5)))
    mean = deflection[len(deflection) // 2:, middle].mean()  # 0.05-0.1 s: several periods of the wet plate
    expected = closed_form(case)
    assert abs(mean / expected - 1.0) < TOLERANCE, f"mean {mean:.4e} m against {expected:.4e} m"


def test_every_window_converged(coarse):
    case, run = coarse
    with open_recording(run) as f:
        change, iterations = f["windows/change"][1:], f["windows/iterations"][1:]
    assert np.all(change <= case["coupling"]["implicit"]["tolerance"]), change.max()
    assert iterations.mean() < 6, iterations.mean()


@pytest.mark.validation
@pytest.mark.timeout(3600)  # above the suite's 600 s: the run alone takes 11 min on 1 thread
@pytest.mark.benchmark(name="1: hydrostatic plate", figure="mean mid-span deflection over 0.1-0.5 s",
                       target="within 3% of the closed form")
def test_full_case_mean_deflection(tmp_path, measured):
    """cases/hydrostatic_plate.toml as it is (spacing 0.0125 m, 0.5 s; about 11 min on 1 thread).
    Measured: -6.882e-5 m over 0.1-0.5 s (+0.32%), 4.8 passes per window."""
    with open(ROOT / "cases" / "hydrostatic_plate.toml", "rb") as f:
        case = tomllib.load(f)
    result = launch(ROOT / "cases" / "hydrostatic_plate.toml", tmp_path / "run", timeout=3600)
    assert result.returncode == 0, result.stderr
    with open_recording(tmp_path / "run") as f:
        nodes = f["structure/nodes/position"][()]
        t = f["structure/result/tick"][()] * 1e-9
        deflection = f["structure/result/displacement"][:, :, 1]
    middle = int(np.argmin(np.abs(nodes[:, 0] - 0.5)))
    mean = deflection[t >= 0.1, middle].mean()
    measured(f"{mean:.3e} m ({mean / closed_form(case) - 1.0:+.2%})")
    assert abs(mean / closed_form(case) - 1.0) < TOLERANCE, mean
