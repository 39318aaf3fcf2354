"""The default run (`./mpsfem run` with no case: cases/small_wave_plate.toml), cut to its first 0.3 s, before the
waves reach the plate: the three processes run it, it ends with the summary figure and the ParaView file and says
where they are, and the plate, held in the air 0.015 m above the still water, carries no load (not one pressure the coupler
passes on is other than zero). (Before the wall
condition's contact rule its underside took the water's pressure carried up across the gap, -240 Pa, and sagged
2.5 mm.) The whole 5 s run is timed in the README's cases table."""

from __future__ import annotations

import subprocess
import sys

import h5py
import numpy as np
from mpsfem_analysis.plot import read_body_displacements


def test_the_default_run_ends_with_its_figure_and_a_plate_in_the_air_carries_nothing(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "mpsfem_launch", "run", "--set", "time.end=0.3", "--output", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "coupled: coupler + fluid + structure" in proc.stderr
    summary, particles = out / "summary.png", out / "snapshots.xdmf"
    assert summary.stat().st_size > 10_000
    assert particles.exists()
    assert str(summary) in proc.stderr and str(particles) in proc.stderr

    record = read_body_displacements(out / "interface.h5")
    assert record is not None and len(record["t"]) == 31  # the start and 30 structure steps of 5 x 2e-3 s
    largest = float(np.abs(record["displacement"][:, :, :2]).max())
    print(f"default run, 0.3 s: largest plate displacement {largest:.3g} m")
    assert largest < 1e-9
    with h5py.File(out / "interface.h5", "r") as f:
        loads = f["fluid/result/pressure"][()]  # every pressure the coupler passed on to the plate
    assert loads.shape[0] >= 150 and not loads.any()
