"""The wave tank's mean level (issue 29, criterion 7): the gauges' mean surface elevation over the whole periods of
the steady window (as the wave study fits its harmonics) and over the last two periods, against the still water.

    .venv/bin/python docs/results/study-waves/mean_level.py RUN

RUN: the output folder of a run of cases/wave_tank_dx*.toml. Prints one line per gauge (mm above the still level)
and the 3.5 m gauge's height, phase and reflection as `study waves` computes them.
"""
import argparse
import pathlib
import tomllib

from mpsfem_analysis.volume import gauge_mean_levels
from mpsfem_analysis.wave_study import analyse_run

GAUGES = ["gauge_3.0", "gauge_3.5", "gauge_4.0"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", type=pathlib.Path)
    run = parser.parse_args().run
    for name, level in gauge_mean_levels(run, GAUGES).items():
        print(f"{name}: mean level over {level.periods} whole periods ({level.start:.2f}-{level.end:.2f} s) "
              f"{level.steady_mm:+.1f} mm; over the last two periods {level.last_mm:+.1f} mm")
    row = analyse_run(tomllib.loads((run / "case.toml").read_text()), run)
    print(f"gauge_3.5: height {row['height_m']:.3f} m ({row['height_error_pct']:+.1f}%), "
          f"phase {row['phase_error_deg']:+.1f} deg, reflection {row['reflection']:.3f}")


if __name__ == "__main__":
    main()
