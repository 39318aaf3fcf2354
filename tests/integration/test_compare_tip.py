"""The free end as the figures read it (mpsfem_analysis.compare_tip): the axis's end node, and a corner of the end
section turned rigidly with the node's rotation, on a made-up record of a plate standing on the floor."""

from __future__ import annotations

import math

import h5py
import numpy as np
import pytest

from mpsfem_analysis.compare_tip import corner_history, tip_history, write_tip_csv

THICKNESS = 0.012


def plate_record(folder, end_states):
    """A run folder whose body 0 stands from (0.3, 0) to (0.3, 0.08) and whose end node takes `end_states`
    ((u, v, theta) per structure step, 1 ms apart); the body's other node stays put."""
    folder.mkdir()
    (folder / "case.toml").write_text(
        f'[[bodies]]\nname = "plate"\nstart = [0.3, 0.0]\nend = [0.3, 0.08]\nthickness = {THICKNESS}\n')
    displacement = np.zeros((len(end_states), 2, 3))
    displacement[:, 1, :] = end_states
    with h5py.File(folder / "interface.h5", "w") as f:
        f.attrs["seconds_per_tick"] = 1e-3
        f["structure/result/displacement"] = displacement
        f["structure/result/tick"] = np.arange(len(end_states))
        f["structure/nodes/body"] = np.zeros(2, dtype=int)
    return folder


def test_a_corner_moves_with_the_end_and_turns_with_it(tmp_path):
    half = 0.5 * THICKNESS
    run = plate_record(tmp_path / "run", [(0.0, 0.0, 0.0), (0.01, -0.002, 0.0), (0.01, -0.002, -math.pi / 2)])
    left = corner_history(run, 0, "left")
    right = corner_history(run, 0, "right")
    assert left.shape == (3, 3)
    np.testing.assert_allclose(left[:, 0], [0.0, 1e-3, 2e-3])
    np.testing.assert_allclose(left[:2, 1:], [[0.0, 0.0], [0.01, -0.002]], atol=1e-15)  # no turn: the end's own
    # A quarter turn clockwise (the top bent over downstream): the upstream corner, half the thickness to the left of
    # the axis (-x), comes to lie half the thickness above the end; the downstream one below it.
    np.testing.assert_allclose(left[2, 1:], [0.01 + half, -0.002 + half], atol=1e-15)
    np.testing.assert_allclose(right[2, 1:], [0.01 - half, -0.002 - half], atol=1e-15)
    np.testing.assert_allclose(tip_history(run, 0, 0)[:, 1], [0.0, 0.01, 0.01])


def test_the_tip_file_holds_the_asked_point(tmp_path):
    run = plate_record(tmp_path / "run", [(0.0, 0.0, 0.0), (0.02, 0.0, -0.5)])
    t, x, y = write_tip_csv(run, tmp_path / "axis")
    assert x[-1] == pytest.approx(0.02)
    t, x, y = write_tip_csv(run, tmp_path / "corner", corner="left")
    rows = np.loadtxt(tmp_path / "corner" / "tip.csv", delimiter=",", skiprows=1)
    assert (tmp_path / "corner" / "tip.csv").read_text().splitlines()[0] == "t,x,y"
    assert rows[-1, 1] == pytest.approx(0.02 + 0.5 * THICKNESS * (1 - math.cos(0.5)), rel=1e-6)
    assert rows[-1, 2] == pytest.approx(0.5 * THICKNESS * math.sin(0.5), rel=1e-6)


def test_a_corner_side_other_than_left_or_right_is_refused(tmp_path):
    run = plate_record(tmp_path / "run", [(0.0, 0.0, 0.0)])
    with pytest.raises(ValueError, match="'middle'"):
        corner_history(run, 0, "middle")
