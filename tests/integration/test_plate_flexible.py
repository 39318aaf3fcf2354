"""Benchmark 4 in full (validation suite: `./mpsfem validate`): the paper's soft plate (cases/plate_flexible_sh0.4.toml)
and the same scene with the rigid plate (cases/plate_rigid_sh0.4.toml), 20 s each at the settings of docs/results
(l0 = 0.015 m, fixed 2e-4 s, coupling tolerance 1e-3, PPE tolerance 1e-8), against the paper's finding (section
3.3): at probe #6 the flexible plate's peak pressure lower than the rigid plate's, and its impact less than half as
long. Per wave period, as mpsfem_analysis.flexible_vs_rigid reckons them (whose functions this uses): the peak of the
5 ms running mean of the samples, and the time around it above 0.1 of that peak; the means over the periods.

Measured (docs/results, 2026-12-22): 1.84 against 1.32 kPa, 31 against 13 ms over nine periods: both fail, the
open problem of the fluid's load on a body face in fast flow (fluid-mps/CASE.md, "The elastic obstacle's load").
About 7.5 h for the flexible plate on 2 threads with the machine to itself and 4 h for the rigid one on 1 thread.
"""

from __future__ import annotations


import numpy as np
import pytest

from coupled_runs import ROOT, launch
from mpsfem_analysis.flexible_vs_rigid import impacts, read_pair, wave_periods  # the figure's own reckoning
from mpsfem_analysis.plate_peaks import running_mean
from mpsfem_launch.overrides import write_variant

SETTINGS = ["fluid.spacing=0.015", "fluid.adaptive_time_step=false", "time.dt=2e-4", "fluid.output_every=250",
            "time.end=20", "fluid.ppe.tolerance=1e-8"]
HOURS = 3600


@pytest.mark.validation
@pytest.mark.timeout(16 * HOURS)
@pytest.mark.xfail(reason="benchmark 4 at l0 = 0.015 m (2026-12-22, the scheme before the wall condition): over nine "
                          "periods the soft plate's 5 ms peak at p6 is 1.84 kPa against the rigid plate's 1.32, its "
                          "impact 31 ms against 13 ms (docs/results/README.md, benchmark 4); not rerun since",
                   strict=False)
@pytest.mark.benchmark(name="4: soft plate", figure="5 ms peak and impact duration at p6, soft against rigid plate",
                       target="a lower peak; under half the duration")
def test_the_soft_plate_is_slammed_less_hard_and_less_long_than_the_rigid_one(tmp_path, measured):
    runs = {}
    for plate, extra in (("rigid", []), ("flexible", ["coupling.implicit.tolerance=1e-3"])):
        case = write_variant(ROOT / "cases" / f"plate_{plate}_sh0.4.toml", SETTINGS + extra, tmp_path / f"{plate}.toml")
        result = launch(case, tmp_path / plate, timeout=12 * HOURS)
        assert result.returncode == 0, result.stderr
        runs[plate] = tmp_path / plate
    case, common = read_pair(runs["rigid"], runs["flexible"], "p6")
    periods = wave_periods(case, common)
    assert len(periods) >= 8, periods
    peak, duration = {}, {}
    for plate, series in common.items():
        peaks, durations = impacts(running_mean(series, 0.005), periods, 0.1)
        peak[plate], duration[plate] = float(np.mean(peaks)), float(np.mean(durations))
    report = f"5 ms peak at p6 {peak} Pa, impact duration {duration} s over {len(periods)} periods"
    measured(f"{peak['flexible'] / 1e3:.2f} against {peak['rigid'] / 1e3:.2f} kPa, "
             f"{duration['flexible'] * 1e3:.0f} against {duration['rigid'] * 1e3:.0f} ms")
    assert peak["flexible"] < peak["rigid"], report
    assert duration["flexible"] < 0.5 * duration["rigid"], report
