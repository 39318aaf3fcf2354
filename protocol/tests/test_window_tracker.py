"""The serve loop's bookkeeping of repeated windows (SPEC.md, "Repeated windows"): from the
ADVANCEs' times alone it must tell a solver when a window starts, is repeated and is accepted,
and reject an iteration that goes back. An iteration may skip numbers: a pass the fluid could not take
(SPEC.md, "A pass a solver cannot take") never reaches the structure."""

import pytest

from mpsfem_protocol import Message, ProtocolError, Time
from mpsfem_protocol.participant import _WindowTracker


def advance(window: int, substep: int, iteration: int) -> Message:
    return Message("ADVANCE", time=Time(window=window, substep=substep, iter=iteration, tick=window * 10 + substep))


def tracker(calls: list[str]) -> _WindowTracker:
    return _WindowTracker(lambda: calls.append("accept"), lambda: calls.append("begin"), lambda: calls.append("repeat"))


def test_two_substep_windows_with_one_repeat():
    calls: list[str] = []
    t = tracker(calls)
    for window, substep, iteration in [(1, 1, 0), (1, 2, 0), (1, 1, 1), (1, 2, 1), (2, 1, 0), (2, 2, 0)]:
        calls.append(f"{window}.{substep}.{iteration}")
        t.before(advance(window, substep, iteration))
    t.at_end()
    assert calls == ["1.1.0", "begin", "1.2.0", "1.1.1", "repeat", "1.2.1", "2.1.0", "accept", "begin", "2.2.0", "accept"]


def test_the_structure_repeats_with_substep_zero():
    calls: list[str] = []
    t = tracker(calls)
    for iteration in range(3):
        t.before(advance(1, 0, iteration))
    assert calls == ["begin", "repeat", "repeat"]


def test_the_structure_repeats_after_a_pass_it_never_saw():
    calls: list[str] = []
    t = tracker(calls)
    for window, iteration in ((1, 0), (1, 2), (1, 3), (2, 1)):  # passes 2 of window 1 and 1 of window 2 failed
        t.before(advance(window, 0, iteration))
    assert calls == ["begin", "repeat", "repeat", "accept", "begin"]


@pytest.mark.parametrize("sequence,field", [
    ([(1, 1, 0), (1, 1, 1), (1, 1, 0)], "time.iter"),  # goes back
    ([(1, 1, 0), (2, 1, 1)], "time.iter"),      # a new window must start at iteration 0
    ([(2, 1, 0), (1, 1, 0)], "time.window"),    # windows only go forward
    ([(1, 1, 0), (1, 2, 0), (1, 2, 1)], "time.substep"),  # a repeat starts at substep 1
])
def test_out_of_order_iterations_are_malformed(sequence, field):
    t = tracker([])
    with pytest.raises(ProtocolError) as error:
        for window, substep, iteration in sequence:
            t.before(advance(window, substep, iteration))
    assert error.value.field == field


def test_a_solver_that_cannot_repeat_says_so():
    from mpsfem_protocol.participant import _cannot_repeat
    t = _WindowTracker(lambda: None, lambda: None, _cannot_repeat)
    t.before(advance(1, 1, 0))
    with pytest.raises(ProtocolError, match="cannot repeat a window"):
        t.before(advance(1, 1, 1))
