"""Benchmarks 2 and 3 in full (validation suite: `./mpsfem validate`): the coupled dam breaks through the elastic
gate (cases/elastic_gate.toml, 0-0.4 s; Antoci et al. 2007 and two codes, cases/reference/elastic_gate/) and on the
elastic obstacle (cases/elastic_obstacle.toml, 0-0.7 s; four codes, cases/reference/elastic_obstacle/), each run as
the case file says. The tip's peak horizontal displacement must lie within the references' spread of peaks widened
by 25%, and its time within the spread of their peak times widened by 0.03 s: the figures and the commands of
docs/results (compare_tip.py, whose functions this uses).

Measured 2026-12-22: the gate peaks at 34.3 mm at 0.105 s (references 39.3-50.1 mm at 0.115-0.164 s): passes
(about 8 min on 1 thread). The obstacle peaks at 30.0 mm at 0.240 s (the codes 45.0-48.3 mm at 0.217-0.260 s;
docs/results: 15.6-32.2 mm in nine runs): its time passes and its peak fails, the open problem of the fluid's load on
a body face in fast flow (fluid-mps/CASE.md, "The elastic obstacle's load"); about 2 min.
"""

from __future__ import annotations

import glob
import sys

import numpy as np
import pytest

from coupled_runs import ROOT, launch

sys.path.insert(0, str(ROOT / "docs" / "results"))
from compare_tip import load_reference, peak, tip_history  # noqa: E402  (the figures' own reading)

DATA = ROOT / "cases" / "reference"
PEAK_MARGIN = 0.25  # of the references' smallest and largest peak
TIME_MARGIN = 0.03  # s, around their earliest and latest peak time


def check_peak(run, references: str) -> None:
    files = sorted(glob.glob(str(DATA / references)))
    if not files:
        pytest.fail(f"reference data not found: {DATA / references}")
    when, value = peak(tip_history(run, 0, 0))
    theirs = np.array([peak(load_reference(path, False)) for path in files])
    low, high = (1 - PEAK_MARGIN) * theirs[:, 1].min(), (1 + PEAK_MARGIN) * theirs[:, 1].max()
    early, late = theirs[:, 0].min() - TIME_MARGIN, theirs[:, 0].max() + TIME_MARGIN
    report = (f"tip x peak {value * 1e3:.2f} mm at {when:.3f} s; references {np.round(theirs[:, 1] * 1e3, 2)} mm "
              f"at {np.round(theirs[:, 0], 3)} s")
    assert early <= when <= late, report
    assert low <= value <= high, report


@pytest.mark.validation
@pytest.mark.timeout(5400)
@pytest.mark.parametrize("case, references", [
    ("elastic_gate", "elastic_gate/*_x*"),
    ("elastic_obstacle", "elastic_obstacle/*.csv"),
])
def test_the_tip_peaks_with_the_references(tmp_path, case, references):
    result = launch(ROOT / "cases" / f"{case}.toml", tmp_path / "run", timeout=5400)
    assert result.returncode == 0, result.stderr
    check_peak(tmp_path / "run", references)
