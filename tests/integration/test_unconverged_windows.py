"""Windows that do not converge (protocol/SPEC.md, "Repeated windows"): the coupler accepts the best pass
of the window, not the last, and the fluid's walls start the next window where they ended this one; a window
whose best pass stays above `unconverged_limit` gets a second round and then stops the run.

On test_implicit_coupling.py's analytic pair (tests/fakes/fake_fluid.py, k = 5).
"""

from __future__ import annotations

import numpy as np
import pytest

from coupled_runs import demo_case, launch, open_recording, write_case

DT, K, END, PASSES = 1e-3, 5, 0.05, 3


def run(tmp_path, implicit: dict, end: float, fake: dict | None = None) -> dict:
    case = demo_case(time={"end": end, "dt": DT}, coupling={"substeps": K, "scheme": "implicit", "implicit": implicit},
                     fluid={"fake": fake or {}})
    result = launch(write_case(tmp_path / "case.toml", case), tmp_path / "run")
    assert result.returncode == 0, result.stderr
    with open_recording(tmp_path / "run") as f:
        return {key: f[key][()] for key in ("iterations/tick", "iterations/change", "windows/change", "windows/iterations",
                                            "fluid/advance/window", "fluid/advance/substep", "fluid/advance/iter",
                                            "fluid/advance/position")}


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    # An added mass three times the plate's and a constant relaxation of 0.9, which diverges on it: passes do
    # not get better one after the other, so the best is often not the last. No pass comes near converging,
    # so unconverged_limit is lifted to accept them.
    return run(tmp_path_factory.mktemp("best_pass"), DIVERGING | {"unconverged_limit": 10.0}, END, {"added_mass": 30.0})


DIVERGING = {"acceleration": "constant", "relaxation": 0.9, "max_iterations": PASSES, "tolerance": 1e-6}


def test_the_best_pass_is_run_again_and_accepted(recording):
    windows = recording["iterations/tick"] // (K * round(DT * 1e9))
    for w in range(1, round(END / (K * DT)) + 1):
        change = recording["iterations/change"][windows == w]
        assert len(change) == PASSES + 1, f"window {w}: {change}"  # the limit, then the best pass again
        assert change[-1] == pytest.approx(change[:PASSES].min(), rel=1e-9), f"window {w}: {change}"
        assert recording["windows/change"][w] == change[-1]
        assert recording["windows/iterations"][w] == PASSES + 1


def test_the_walls_move_on_without_a_jump(tmp_path):
    # One pass per window (no added mass, so it stays stable): the structure's answer differs from the motion
    # the fluid was given by about 0.15% each window. The accepted motion, substep by substep, must bend no more
    # where windows meet than inside them (the first window, from rest, is 100% off: unconverged_limit
    # lifted). Measured: second differences up to 1.35 times the largest inside
    # (4.3 times when each window started from the structure's answer).
    r = run(tmp_path, {"max_iterations": 1, "tolerance": 1e-9, "unconverged_limit": 10.0}, 0.5)
    y, substep = r["fluid/advance/position"][:, 0, 1], r["fluid/advance/substep"]
    bend = np.abs(y[2:] - 2.0 * y[1:-1] + y[:-2])
    at_joint = (substep[1:-1] == K) | (substep[1:-1] == 1)
    assert bend[at_joint].max() <= 2.0 * bend[~at_joint].max(), (bend[at_joint].max(), bend[~at_joint].max())


def test_a_window_far_from_converging_stops_the_run_after_a_second_round(tmp_path):
    # The diverging pair above with the default unconverged_limit (1e-2): the first window's passes stay 100%
    # apart, it gets a second round of PASSES, then the run stops naming the window and the key; the recording
    # keeps every pass made.
    case = demo_case(time={"end": END, "dt": DT}, coupling={"substeps": K, "scheme": "implicit", "implicit": DIVERGING},
                     fluid={"fake": {"added_mass": 30.0}})
    result = launch(write_case(tmp_path / "case.toml", case), tmp_path / "run")
    assert result.returncode != 0 and "coupler stopped first (exit 3)" in result.stderr, result.stderr
    assert f"window 1 did not converge: no pass came within [coupling.implicit] unconverged_limit = 0.01 in {2 * PASSES} passes" in result.stderr
    assert f"window 1: no pass within [coupling.implicit] unconverged_limit = 0.01 after {PASSES} passes" in result.stderr
    with open_recording(tmp_path / "run") as f:
        change = f["iterations/change"][()]
    assert len(change) == 2 * PASSES and np.all(change > 1e-2), change
