"""A stand-in for mpsfem-fluid in a fluid-only run (`[fluid] solver = "external"`, command = [python, this]):
writes DIR/fluid.h5 and DIR/snapshots/ as mpsfem-fluid does (fluid-mps/CASE.md, "Output"), from formulas, in
well under a second, so the study and plot machinery can be tested on known answers.

- Level probes: still depth + the piston's linear wave at the gauge (mpsfem_analysis.wave_analysis.PistonWave),
  its height times [fluid] fake_height_factor (default 1), delayed by fake_delay seconds (default 0), plus a
  reflected wave of fake_reflection times the incident amplitude (default 0) travelling back to the paddle.
- Pressure probes: one impact per wave period, a Gaussian pulse (width 5 ms) at t_n = fake_impact_start + n T
  + (x - x_first) / 2 m/s, whose peak is fake_impact_peak (Pa) * (1 + probe index / 10) * (1.2 on odd n, 0.8
  on even n), on a flat 100 Pa; the periods before fake_impact_start carry nothing.
- steps: rows at the case's dt (adaptive: dt alternating between dt and dt/2), fluid_particles = 1234.
- SIGTERM closes the files and exits 130.
- `--resume` is taken and noted (attribute `resumed`); the record is made anew from the formulas.
- Snapshots at every 0.5 s: a block of fluid particles under the still level and a wall row, with pressure.
"""

from __future__ import annotations

import argparse
import signal
import sys
import tomllib
from pathlib import Path

import h5py
import numpy as np

from mpsfem_analysis.wave_analysis import wave_from_case


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--case", type=Path, required=True)
    parser.add_argument("--output", type=Path, required=True)
    parser.add_argument("--resume", action="store_true", help="as mpsfem-fluid takes it; the record is made anew")
    args = parser.parse_args()
    # Stopped from outside, it leaves closed, readable files, as mpsfem-fluid does.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(130))
    case = tomllib.loads(args.case.read_text())
    fluid = case["fluid"]
    end, dt = float(case["time"]["end"]), float(case["time"]["dt"])
    if fluid.get("adaptive_time_step", False):
        steps = np.tile([dt, dt / 2], int(end / (1.5 * dt)) + 2)
    else:
        steps = np.full(int(round(end / dt)) + 1, dt)
    t = np.cumsum(steps)
    t = t[t <= end + 1e-9]
    wave = wave_from_case(case)
    args.output.mkdir(parents=True, exist_ok=True)
    with h5py.File(args.output / "fluid.h5", "w") as f:
        f.attrs["case"] = str(args.case)
        f.attrs["resumed"] = args.resume  # for the tests: whether the study asked to go on
        f.attrs["spacing"] = float(fluid["spacing"])
        n = len(t)
        rows = np.column_stack([t, np.diff(np.concatenate([[0.0], t])), np.full(n, 9.0), np.full(n, 1e-9),
                                np.full(n, 0.5), np.full(n, 1234.0), np.full(n, 1300.0)])
        f["steps"] = rows
        probes = f.create_group("probes")
        pressure_probes = [p for p in case.get("probes", []) if p["type"] == "pressure"]
        x_first = pressure_probes[0]["at"][0] if pressure_probes else 0.0
        for p in case.get("probes", []):
            if p["type"] == "level":
                x = float(p["x"])
                delay = float(fluid.get("fake_delay", 0.0))
                scale = float(fluid.get("fake_height_factor", 1.0))
                kr = float(fluid.get("fake_reflection", 0.0))
                incident = scale * wave.linear(x, t - delay)
                # The reflected wave: H/2 kr cos(k x + w t + 0.7), faded in with the incident one.
                reflected = kr * scale * wave.envelope(t - x / wave.group_speed) * wave.height / 2 * np.cos(
                    wave.k * x + wave.omega * t + 0.7)
                value = wave.depth + incident + reflected
            else:
                i = pressure_probes.index(p)
                start = float(fluid.get("fake_impact_start", 0.0))
                peak = float(fluid.get("fake_impact_peak", 1000.0)) * (1 + i / 10)
                value = np.full_like(t, 100.0)
                for m in range(int(end / wave.period) + 2):
                    tn = start + m * wave.period + (p["at"][0] - x_first) / 2.0
                    if tn < start:
                        continue
                    value += peak * (1.2 if m % 2 else 0.8) * np.exp(-0.5 * ((t - tn) / 0.005) ** 2)
            probes[p["name"]] = np.column_stack([t, value])
    snapshots = args.output / "snapshots"
    snapshots.mkdir(exist_ok=True)
    l0 = float(fluid["spacing"])
    xs, ys = np.meshgrid(np.arange(l0 / 2, float(case["tank"]["width"]), l0), np.arange(l0 / 2, wave.depth, l0))
    wall = np.column_stack([np.arange(0, float(case["tank"]["width"]), l0), np.full(xs.shape[1], -l0 / 2)])
    position = np.vstack([np.column_stack([xs.ravel(), ys.ravel()]), wall])
    kind = np.concatenate([np.zeros(xs.size, dtype=np.int32), np.ones(len(wall), dtype=np.int32)])
    for step, time in enumerate(np.arange(0.0, end + 1e-9, 0.5)):
        with h5py.File(snapshots / f"step_{step * 1000:06d}.h5", "w") as f:
            f.attrs["time"], f.attrs["step"] = float(time), step * 1000
            f["position"] = position
            f["velocity"] = np.column_stack([np.sin(position[:, 0] + time), np.cos(position[:, 1])]) * 0.1
            f["pressure"] = 1000 * 9.81 * (wave.depth - position[:, 1])
            f["kind"] = kind
            f["free_surface"] = np.zeros(len(kind), dtype=np.int8)
            f["id"] = np.arange(len(kind))
    print(f"@progress time={end} end={end} steps={len(t)}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
