"""A pass the fluid cannot take (protocol/SPEC.md, "A pass a solver cannot take").

The fake fluid is told to fail given passes of given windows, at their second substep, as a fluid that a
trial motion broke would. Under implicit coupling the coupler runs the window again with half the change of
the motion from the last one the fluid took, so the run ends where the run without failures ends; the
staggered scheme cannot repeat a window and stops with the fluid's reason. The set-up is
test_implicit_coupling.py's: an added mass three times the plate's, k = 5, tolerance 1e-6.
"""

from __future__ import annotations

import numpy as np
import pytest

from coupled_runs import demo_case, launch, open_recording, write_case

DT, K, END = 1e-3, 5, 0.1
FAILED = [[3, 1], [3, 2], [6, 2]]  # [window, pass]: the first two passes of window 3, the first trial of window 6


def run(tmp_path, name: str, fail_passes: list, coupling: dict | None = None):
    if coupling is None:
        coupling = {"scheme": "implicit", "implicit": {"tolerance": 1e-6}}
    case = demo_case(time={"end": END, "dt": DT}, coupling={"substeps": K, **coupling},
                     fluid={"fake": {"added_mass": 30.0, "fail_passes": fail_passes}})
    output = tmp_path / name
    return launch(write_case(tmp_path / f"{name}.toml", case), output), output


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("failed_pass")
    plain, plain_run = run(tmp, "plain", [])
    assert plain.returncode == 0, plain.stderr
    failing, failing_run = run(tmp, "failing", FAILED)
    return plain_run, failing, failing_run


def heave(output) -> np.ndarray:
    with open_recording(output) as f:
        return f["structure/result/displacement"][:, 0, 1]


def test_the_run_goes_on_to_the_same_motion(runs):
    plain_run, failing, failing_run = runs
    assert failing.returncode == 0, failing.stderr
    a, b = heave(plain_run), heave(failing_run)
    assert a.shape == b.shape
    # Both converge every window to 1e-6; they take different passes there, so they agree to about that.
    assert np.max(np.abs(a - b)) <= 1e-6 * np.max(np.abs(a))  # measured: 1.7e-9
    told = [line for line in (failing_run / "logs" / "coupler.log").read_text().splitlines() if "could not take" in line]
    assert len(told) == len(FAILED), told
    # Window 3 had no pass taken yet: it halves the change twice. Window 6's failed trial is replaced by the
    # relaxation step from its first pass, forgetting what the quasi-Newton update had learnt.
    assert [line.rsplit("; ", 1)[1] for line in told] == ["trying half the change"] * 2 + [
        "trying the relaxation step from the last pass it took"]


def test_failed_passes_are_recorded_as_such(runs):
    _, _, failing_run = runs
    with open_recording(failing_run) as f:
        window = f["iterations/tick"][()] // f.attrs["fluid_dt_ticks"] // K
        change = f["iterations/change"][()]
    failed = [(int(w), int((window[: i + 1] == w).sum())) for i, w in enumerate(window) if np.isnan(change[i])]
    assert failed == [tuple(p) for p in FAILED]


def test_the_fluid_record_has_a_nan_row_where_a_pass_failed(runs):
    _, _, failing_run = runs
    with open_recording(failing_run) as f:
        window, substep, iteration = (f["fluid/advance/" + n][()] for n in ("window", "substep", "iter"))
        pressure, result_tick = f["fluid/result/pressure"][()], f["fluid/result/tick"][()]
        advance_tick = f["fluid/advance/tick"][()]
    np.testing.assert_array_equal(result_tick, advance_tick)  # row for row
    nan_rows = np.flatnonzero(np.isnan(pressure).all(axis=1))
    assert [(int(window[r]), int(iteration[r]) + 1, int(substep[r])) for r in nan_rows] == [(w, p, 2) for w, p in FAILED]
    assert np.isfinite(np.delete(pressure, nan_rows, axis=0)).all()


def test_a_retry_halves_the_change_from_the_window_start_carried_on(runs):
    _, _, failing_run = runs
    with open_recording(failing_run) as f:
        adv = f["fluid/advance"]
        pick = (adv["window"][()] == 3) & (adv["substep"][()] == 1)
        y = {int(i): p[0, 1] for i, p in zip(adv["iter"][pick], adv["position"][pick])}
        start_y = f["structure/result/displacement"][2, 0, 1]  # the end of window 2
        start_v = f["structure/result/velocity"][2, 0, 1]
        reference_y = f["fluid/points/position"][0, 1]
    # After one substep the motion is linear in the window-end iterate, so the passes' positions there are
    # carried-on + 2^-n (prediction - carried-on), n = 0, 1, 2.
    carried_on = reference_y + start_y + DT * start_v
    assert 2.0 * y[1] - y[0] == pytest.approx(carried_on, abs=1e-12)
    assert y[2] - carried_on == pytest.approx(0.25 * (y[0] - carried_on), abs=1e-12)
    assert abs(y[0] - carried_on) > 1e-9  # the prediction's acceleration term was not nothing


def test_the_retries_are_bounded(tmp_path):
    result, _ = run(tmp_path, "hopeless", [[3, p] for p in range(1, 8)],
                    {"scheme": "implicit", "implicit": {"tolerance": 1e-6, "retries": 2}})
    assert result.returncode != 0
    assert "told to fail pass 3 of window 3" in result.stderr
    assert "tried 2 gentler motions in window 3" in result.stderr, result.stderr


def test_the_staggered_scheme_stops_with_the_fluids_reason(tmp_path):
    result, _ = run(tmp_path, "staggered", [[3, 1]], {})
    assert result.returncode != 0
    assert "coupler: fluid failed: fake fluid: told to fail pass 1 of window 3" in result.stderr, result.stderr
