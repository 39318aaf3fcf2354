"""mpsfem_analysis.volume on known arrangements and records: the outline of a lattice block is the particles' own
area (less the (1 - pi/4) l0^2 its rounded corners leave out), two blocks apart add up, a gap wider than 1.5 l0
is not water, and a droplet counts as a disc; a gauge that stands 4 mm above the still water under a regular wave reads +4 mm over whole periods."""

from __future__ import annotations

import math

import h5py
import numpy as np
import pytest
import tomli_w

from mpsfem_analysis.volume import gauge_mean_levels, mean_over, outline_area

L0 = 0.01


def block(nx: int, ny: int, x0: float = 0.0, spacing: float = L0) -> np.ndarray:
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    return np.column_stack([x0 + (i.ravel() + 0.5) * spacing, (j.ravel() + 0.5) * spacing])


def lattice_ratio(count: int) -> float:
    return 1.0 - (1.0 - math.pi / 4) / count


def test_a_lattice_block_fills_its_particles_area():
    centres = block(40, 25)
    assert outline_area(centres, L0) / (len(centres) * L0**2) == pytest.approx(lattice_ratio(len(centres)), rel=1e-12)


def test_two_blocks_apart_add_up_and_a_loose_block_fills_more():
    left, right = block(20, 10), block(20, 10, x0=0.2 + 3 * L0)
    both = outline_area(np.vstack([left, right]), L0)
    assert both == pytest.approx(outline_area(left, L0) + outline_area(right, L0), rel=1e-12)
    droplet = np.array([[0.5, 0.5]])
    assert outline_area(np.vstack([left, droplet]), L0) == pytest.approx(outline_area(left, L0) + math.pi * L0**2 / 4,
                                                                         rel=1e-12)
    loose = block(20, 10, spacing=1.05 * L0)
    assert outline_area(loose, L0) / (len(loose) * L0**2) == pytest.approx(1.05**2, rel=0.02)


def test_the_mean_over_whole_periods_is_the_offset():
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.2e-3, 1.8e-3, 20000))
    eta = 0.004 + 0.075 * np.cos(2 * math.pi * t / 1.2 - 0.3)
    assert mean_over(t, eta, 2.4, 2.4 + 5 * 1.2) == pytest.approx(0.004, abs=2e-5)  # the samples nearest the ends: part of a step
    with pytest.raises(ValueError, match="fewer than two samples"):
        mean_over(t, eta, 100.0, 101.0)


def test_a_gauge_above_the_still_water_reads_its_offset(tmp_path):
    depth, height, period = 1.05, 0.15, 1.2
    case = {
        "fluid": {"solver": "mps", "spacing": 0.05},
        "tank": {"width": 7.5, "height": 1.5},
        "water": {"blocks": [{"x": [0.0, 7.5], "y": [0.0, depth]}]},
        "wavemaker": {"type": "piston", "height": height, "period": period, "ramp_periods": 2},
        "probes": [{"name": "gauge_3.5", "type": "level", "x": 3.5}],
        "time": {"end": 13.5, "dt": 1e-3},
    }
    (tmp_path / "case.toml").write_text(tomli_w.dumps(case))
    t = np.arange(0.0, 13.5 + 1e-9, 1e-3)
    level = depth + 0.004 + 0.5 * height * np.cos(2 * math.pi * t / period - 1.0)
    with h5py.File(tmp_path / "fluid.h5", "w") as f:
        f.create_dataset("probes/gauge_3.5", data=np.column_stack([t, level]))
    levels = gauge_mean_levels(tmp_path, ["gauge_3.5"])
    assert levels["gauge_3.5"].periods >= 5
    assert levels["gauge_3.5"].steady_mm == pytest.approx(4.0, abs=0.01)
    assert levels["gauge_3.5"].last_mm == pytest.approx(4.0, abs=0.01)
    with pytest.raises(KeyError, match="gauge_9"):
        gauge_mean_levels(tmp_path, ["gauge_9"])
