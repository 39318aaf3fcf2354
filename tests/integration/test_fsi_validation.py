"""Benchmarks 2 and 3 in full (validation suite: `./mpsfem validate`): the coupled dam breaks through the elastic
gate (cases/elastic_gate.toml, 0-0.4 s; Antoci et al. 2007 and two codes, cases/reference/elastic_gate/) and on the
elastic obstacle (cases/elastic_obstacle.toml, 0-0.7 s; four codes, cases/reference/elastic_obstacle/), each run as
the case file says. The tip's peak horizontal displacement must lie within the references' spread of peaks widened
by 25%, and its time within the spread of their peak times widened by 0.03 s: the figures and the commands of
docs/results (compare_tip.py, whose functions this uses).

Issue 29's criteria 5 and 6 on the same runs: the gate inside the three references' band widened by 5 mm over
0-0.4 s with its peak in 39-50 mm; the obstacle's peak within 10% of the four codes' mean at 0.20-0.28 s.

The obstacle is read where the four codes report it, at its top-left corner (obstacle_top); the gate at its free
end's axis, as its references give it.

Measured 2026-12-24 (one scheme, wall condition with its contact rule, the corotational beam's damping on its
deformation only): the gate peaks at 39.2 mm at 0.102 s and stays in the band, 6-11 min on 1 thread. 2026-12-25,
the obstacle at the case's 0.003 m: its corner peaks at 42.6 mm at 0.235 s (-8.5% of the codes' mean 46.5 mm),
11-14 min on 1 thread.
"""

from __future__ import annotations

import glob
import os
import subprocess
import sys
import tomllib

import numpy as np
import pytest

from coupled_runs import ROOT, launch, write_case
from mpsfem_analysis.compare_tip import corner_history, load_reference, peak, tip_history  # the figures' own reading

DATA = ROOT / "cases" / "reference"
PEAK_MARGIN = 0.25  # of the references' smallest and largest peak
TIME_MARGIN = 0.03  # s, around their earliest and latest peak time


def gate_tip(run) -> np.ndarray:
    """Rows (t, x) of the gate's free end, its axis, as the references give it."""
    return tip_history(run, 0, 0)


def obstacle_top(run) -> np.ndarray:
    """Rows (t, x) of the obstacle's top-left corner, the point the four codes report (its upstream face is the
    left of the plate's axis from foot to top; docs/results/elastic_obstacle/make_tip.py)."""
    return corner_history(run, 0, "left")[:, :2]


def check_peak(rows, references: str, measured) -> None:
    files = sorted(glob.glob(str(DATA / references)))
    if not files:
        pytest.fail(f"reference data not found: {DATA / references}")
    when, value = peak(rows)
    theirs = np.array([peak(load_reference(path, False)) for path in files])
    low, high = (1 - PEAK_MARGIN) * theirs[:, 1].min(), (1 + PEAK_MARGIN) * theirs[:, 1].max()
    early, late = theirs[:, 0].min() - TIME_MARGIN, theirs[:, 0].max() + TIME_MARGIN
    report = (f"tip x peak {value * 1e3:.2f} mm at {when:.3f} s; references {np.round(theirs[:, 1] * 1e3, 2)} mm "
              f"at {np.round(theirs[:, 0], 3)} s")
    measured(f"{value * 1e3:.1f} mm at {when:.3f} s")
    assert early <= when <= late, report
    assert low <= value <= high, report


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """One run of each case, as its file says, shared by the checks (launched when a check first asks for it)."""
    done = {}

    def run(case: str):
        if case not in done:
            out = tmp_path_factory.mktemp(case) / "run"
            result = launch(ROOT / "cases" / f"{case}.toml", out, timeout=5400)
            assert result.returncode == 0, result.stderr
            done[case] = out
        return done[case]

    return run


@pytest.mark.validation
@pytest.mark.timeout(5400)
@pytest.mark.parametrize("case, reading, references", [
    pytest.param("elastic_gate", gate_tip, "elastic_gate/*_x*", marks=pytest.mark.benchmark(
        name="2: elastic gate", figure="tip x peak and its time",
        target="the references' peaks -25%/+25%, their times +-0.03 s")),
    pytest.param("elastic_obstacle", obstacle_top, "elastic_obstacle/*.csv", marks=pytest.mark.benchmark(
        name="3: elastic obstacle", figure="tip x peak and its time",
        target="the references' peaks -25%/+25%, their times +-0.03 s")),
])
def test_the_tip_peaks_with_the_references(runs, case, reading, references, measured):
    check_peak(reading(runs(case)), references, measured)


def gate_band(t):
    """The lowest and highest of the three references' x at t (a curve that ends early held at its last value)."""
    files = sorted(glob.glob(str(DATA / "elastic_gate" / "*_x*")))
    if len(files) != 3:
        pytest.fail(f"expected three reference curves in {DATA / 'elastic_gate'}, found {len(files)}")
    curves = [load_reference(path, path.endswith(".txt")) for path in files]
    values = np.array([np.interp(t, c[:, 0], c[:, 1]) for c in curves])
    return values.min(axis=0), values.max(axis=0)


@pytest.mark.validation
@pytest.mark.timeout(5400)
@pytest.mark.benchmark(name="2: elastic gate", figure="tip x over 0-0.4 s and its peak (issue 29)",
                       target="inside the references' band + 5 mm; peak 39-50 mm")
def test_issue29_gate_stays_in_the_band_and_peaks_at_39_to_50_mm(runs, measured):
    rows = gate_tip(runs("elastic_gate"))
    inside = rows[:, 0] <= 0.4
    t, x = rows[inside, 0], rows[inside, 1]
    assert len(t) > 700, f"{len(t)} structure steps over 0-0.4 s"
    low, high = gate_band(t)
    outside = np.maximum(low - 0.005 - x, x - high - 0.005)
    worst = int(np.argmax(outside))
    measured(f"peak {x.max() * 1e3:.1f} mm; {outside[worst] * 1e3:+.1f} mm past the band + 5 mm at worst")
    assert outside[worst] <= 0.0, f"x = {x[worst] * 1e3:.1f} mm at {t[worst]:.3f} s, band + 5 mm " \
        f"{(low[worst] - 0.005) * 1e3:.1f}-{(high[worst] + 0.005) * 1e3:.1f} mm"
    assert 0.039 <= x.max() <= 0.050, f"peak {x.max() * 1e3:.1f} mm"


@pytest.mark.validation
@pytest.mark.timeout(5400)
@pytest.mark.benchmark(name="3: elastic obstacle", figure="top-left corner's x peak against the four codes' mean (issue 29)",
                       target="within 10% of the mean, at 0.20-0.28 s")
def test_issue29_obstacle_peaks_within_10_percent_of_the_codes_mean(runs, measured):
    files = sorted(glob.glob(str(DATA / "elastic_obstacle" / "*.csv")))
    assert len(files) == 4, f"expected the four codes' curves, found {len(files)}"
    mean = np.mean([peak(load_reference(path, False))[1] for path in files])
    when, value = peak(obstacle_top(runs("elastic_obstacle")))
    measured(f"{value * 1e3:.1f} mm at {when:.3f} s ({value / mean - 1:+.1%} of {mean * 1e3:.1f} mm)")
    assert 0.20 <= when <= 0.28, f"peak at {when:.3f} s"
    assert abs(value / mean - 1) <= 0.10, f"peak {value * 1e3:.1f} mm against the codes' mean {mean * 1e3:.1f} mm"


def obstacle_variant(tmp_path, name: str, overrides: dict, threads: int = 1) -> float:
    """The obstacle's tip peak [m] of a run of its case with `overrides` ({"section.key": value}) on `threads` threads."""
    with open(ROOT / "cases" / "elastic_obstacle.toml", "rb") as f:
        case = tomllib.load(f)
    for dotted, value in overrides.items():
        *sections, key = dotted.split(".")
        target = case
        for part in sections:
            target = target.setdefault(part, {})
        target[key] = value
    out = tmp_path / name
    result = subprocess.run([sys.executable, "-m", "mpsfem_launch", "run", str(write_case(tmp_path / f"{name}.toml", case)),
                             "--output", str(out)], capture_output=True, text=True, timeout=5400,
                            env=dict(os.environ, OMP_NUM_THREADS=str(threads)))
    assert result.returncode == 0, result.stderr
    return peak(obstacle_top(out))[1]


@pytest.mark.validation
@pytest.mark.timeout(5 * 5400)
@pytest.mark.benchmark(name="3: elastic obstacle", figure="tip x peak across PPE and structure tolerances, threads, solvers",
                       target="spread within 5%")
def test_issue29_obstacle_peak_is_robust_within_5_percent(runs, tmp_path, measured):
    """Criterion 6's robustness: runs that differ only in the PPE tolerance (1e-6, 1e-8), the structure's tolerance
    (1e-8, 1e-10), the thread count (1, 2) or the structure solver (fem-beam, OpenSees) peak within 5% of each
    other. Measured 2026-12-25 at the case's 0.003 m, the top-left corner, one run each: 42.6, 42.2, 41.6, 41.9 and
    41.5 mm (2.7%), 10-20 min each."""
    peaks = {
        "as the case says": peak(obstacle_top(runs("elastic_obstacle")))[1],
        "PPE tolerance 1e-8": obstacle_variant(tmp_path, "ppe", {"fluid.ppe.tolerance": 1e-8}),
        "structure tolerance 1e-10": obstacle_variant(tmp_path, "structure", {"structure.tolerance": 1e-10}),
        "2 threads": obstacle_variant(tmp_path, "threads", {}, threads=2),
        "OpenSees": obstacle_variant(tmp_path, "opensees", {"structure.solver": "opensees"}),
    }
    values = np.array(list(peaks.values()))
    spread = values.max() / values.min() - 1
    measured(f"spread {spread:.1%} ({values.min() * 1e3:.1f}-{values.max() * 1e3:.1f} mm)")
    assert len(values) == 5
    assert spread <= 0.05, f"peaks {({k: round(v * 1e3, 2) for k, v in peaks.items()})} mm: spread {spread:.1%}"
