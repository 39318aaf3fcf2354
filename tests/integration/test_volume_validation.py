"""Issue 29, criterion 7 in moving water (validation suite: `./mpsfem validate`), each case run as its file says:

- the dam break on a wall (cases/dambreak_pressure.toml, about 4 min): the fluid's outline area
  (mpsfem_analysis.volume) within 2% of the particles' own area in every snapshot until the front reaches the far
  wall;
- the wave tank at l0 = 0.015 m (cases/wave_tank_dx0.015.toml with its Courant-limited step, to 13.5 s as the wave
  study runs it, about 25 min on 1 thread): the mean level at the 3.0, 3.5 and 4.0 m gauges over the steady window's
  whole periods within 3 mm of the still water.

Both are expected failures with what was measured (docs/results/README.md: "Dam break on a wall with pressure
sensors" and "Wave study").
"""

from __future__ import annotations

import tomllib

import pytest

from coupled_runs import ROOT, launch, write_case
from mpsfem_analysis.volume import gauge_mean_levels, outline_history

GAUGES = ["gauge_3.0", "gauge_3.5", "gauge_4.0"]


def run_case(tmp_path, name: str, end: float | None = None):
    with open(ROOT / "cases" / f"{name}.toml", "rb") as f:
        case = tomllib.load(f)
    if end is not None:
        case["time"]["end"] = end
    out = tmp_path / "run"
    result = launch(write_case(tmp_path / f"{name}.toml", case), out, timeout=5400)
    assert result.returncode == 0, result.stderr
    return case, out


@pytest.mark.validation
@pytest.mark.timeout(5400)
@pytest.mark.benchmark(name="dam break on a wall", figure="fluid outline area / particles' area until the front "
                       "reaches the far wall (issue 29)", target="within 2%")
@pytest.mark.xfail(reason="measured 2026-12-25: 1.032 when the front reaches the far wall at 0.61 s (1.0035 at "
                   "0.12 s, 1.016 at 0.35 s): the surface layer loosens", strict=False)
def test_issue29_dam_break_keeps_its_outline_area(tmp_path, measured):
    case, run = run_case(tmp_path, "dambreak_pressure")
    spacing, width = case["fluid"]["spacing"], case["tank"]["width"]
    rows = outline_history(run, spacing)
    reached = rows[:, 3] >= width - spacing  # the first row of water against the far wall
    assert reached.any(), f"the front reached {rows[:, 3].max():.3f} m of the {width} m tank"
    upto = rows[: int(reached.argmax()) + 1]
    assert len(upto) >= 10, f"{len(upto)} snapshots before the front reaches the far wall"
    worst = int(abs(upto[:, 2] - 1).argmax())
    measured(f"{upto[-1, 2]:.3f} at {upto[-1, 0]:.2f} s (worst {upto[worst, 2]:.3f} at {upto[worst, 0]:.2f} s), "
             f"{len(upto)} snapshots")
    assert abs(upto[worst, 2] - 1) <= 0.02, f"outline {upto[worst, 2]:.4f} of N l0^2 at {upto[worst, 0]:.3f} s"


@pytest.mark.validation
@pytest.mark.timeout(5400)
@pytest.mark.benchmark(name="wave study", figure="mean level at 3.0 / 3.5 / 4.0 m over whole periods, l0 = 0.015 m, "
                       "13.5 s (issue 29)", target="within 3 mm of the still water")
@pytest.mark.xfail(reason="measured 2026-12-24 and 2026-12-25: +6.0 / +6.5 / +5.9 mm (+19.9 / +20.9 / +21.3 "
                   "before the source's number density over 4 l0)", strict=False)
def test_issue29_wave_tank_keeps_its_mean_level(tmp_path, measured):
    _, run = run_case(tmp_path, "wave_tank_dx0.015", end=13.5)
    levels = gauge_mean_levels(run, GAUGES)
    measured(" / ".join(f"{levels[name].steady_mm:+.1f}" for name in GAUGES) + " mm")
    for name in GAUGES:
        assert levels[name].periods >= 3, f"{name}: {levels[name].periods} whole periods"
        assert abs(levels[name].steady_mm) <= 3.0, f"{name}: {levels[name].steady_mm:+.1f} mm"
