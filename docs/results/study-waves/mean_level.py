"""The wave tank's mean level (issue 29, criterion 7): the gauges' mean surface elevation over the whole periods of
the steady window (as the wave study fits its harmonics) and over the last two periods, against the still water.

    .venv/bin/python docs/results/study-waves/mean_level.py RUN

RUN: the output folder of a run of cases/wave_tank_dx*.toml. Prints one line per gauge (mm above the still level)
and the 3.5 m gauge's height, phase and reflection as `study waves` computes them.
"""
import argparse
import pathlib
import tomllib

import numpy as np

from mpsfem_analysis.wave_analysis import steady_window, wave_from_case
from mpsfem_analysis.wave_study import analyse_run, read_fluid

GAUGES = {"gauge_3.0": 3.0, "gauge_3.5": 3.5, "gauge_4.0": 4.0}


def mean_over(t: np.ndarray, eta: np.ndarray, start: float, end: float) -> float:
    inside = (t >= start) & (t <= end)
    return float(np.trapezoid(eta[inside], t[inside]) / (t[inside][-1] - t[inside][0]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", type=pathlib.Path)
    run = parser.parse_args().run
    case = tomllib.loads((run / "case.toml").read_text())
    wave = wave_from_case(case)
    _, probes = read_fluid(run / "fluid.h5")
    for name, x in GAUGES.items():
        t, level = probes[name][:, 0], probes[name][:, 1]
        start, end, periods = steady_window(float(t[-1]), wave, x)
        steady = 1000 * (mean_over(t, level, start, end) - wave.depth)
        last = 1000 * (mean_over(t, level, float(t[-1]) - 2 * wave.period, float(t[-1])) - wave.depth)
        print(f"{name}: mean level over {periods} whole periods ({start:.2f}-{end:.2f} s) {steady:+.1f} mm; "
              f"over the last two periods {last:+.1f} mm")
    row = analyse_run(case, run)
    print(f"gauge_3.5: height {row['height_m']:.3f} m ({row['height_error_pct']:+.1f}%), "
          f"phase {row['phase_error_deg']:+.1f} deg, reflection {row['reflection']:.3f}")


if __name__ == "__main__":
    main()
