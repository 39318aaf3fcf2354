"""Whether a run's water keeps its volume (issue 29, criterion 7), read from its records.

- `outline_area`: the area of the region the fluid particles fill, from their centres: the union of the Delaunay
  triangles whose edges are all shorter than 1.5 l0, grown by half a spacing (its area + perimeter l0/2 +
  pi l0^2/4 per piece, less per hole; a particle in no such triangle counts as a disc of diameter l0). On the start lattice of a rectangular block it is the particles' own area N l0^2 less the
  (1 - pi/4) l0^2 that its rounded corners leave out.
- `outline_history`: that area over a run's snapshots, as a fraction of N l0^2, with the front's x.
- `gauge_mean_levels`: each level gauge's mean elevation above the still water over the whole wave periods of the
  steady window (the window the wave study fits its harmonics over), and over the record's last two periods.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
from matplotlib.tri import Triangulation

from mpsfem_analysis.wave_analysis import steady_window, wave_from_case
from mpsfem_analysis.wave_study import gauge_x, read_fluid

LONGEST_EDGE = 1.5  # spacings: a triangle with a longer edge spans a gap in the water, not water


def outline_area(centres: np.ndarray, spacing: float) -> float:
    """The area [m^2] of the region the particles at `centres` (rows x, y) fill, each standing for spacing^2."""
    triangles = Triangulation(centres[:, 0], centres[:, 1]).triangles
    corners = centres[triangles]
    edges = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=2)
    triangles = triangles[edges.max(axis=1) < LONGEST_EDGE * spacing]
    a, b, c = (centres[triangles[:, k]] for k in range(3))
    area = 0.5 * np.abs((b - a)[:, 0] * (c - a)[:, 1] - (c - a)[:, 0] * (b - a)[:, 1]).sum()
    sides = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    unique, count = np.unique(sides, axis=0, return_counts=True)
    boundary = unique[count == 1]
    perimeter = np.linalg.norm(centres[boundary[:, 0]] - centres[boundary[:, 1]], axis=1).sum()
    # Grown by r, each piece gains its perimeter times r and pi r^2 once per piece less once per hole: the Euler
    # characteristic V - E + F of the kept triangles counts pieces less holes. A particle in no kept triangle (a
    # droplet) is a piece of its own, a disc.
    corners_used = np.unique(triangles)
    pieces_less_holes = len(corners_used) - len(unique) + len(triangles)
    alone = len(centres) - len(corners_used)
    r = 0.5 * spacing
    return area + r * perimeter + np.pi * r * r * (pieces_less_holes + alone)


def outline_history(run: Path, spacing: float) -> np.ndarray:
    """Rows (t, fluid particles, outline area / (N spacing^2), front x) over the snapshots of `run`, in time order."""
    snapshots = sorted((Path(run) / "snapshots").glob("step_*.h5"))
    if not snapshots:
        raise FileNotFoundError(f"{Path(run) / 'snapshots'}: no snapshots")
    rows = []
    for path in snapshots:
        with h5py.File(path, "r") as f:
            fluid = f["position"][()][f["kind"][()] == 0]
            time = float(f.attrs["time"])
        rows.append((time, len(fluid), outline_area(fluid, spacing) / (len(fluid) * spacing ** 2), fluid[:, 0].max()))
    return np.array(rows)


def mean_over(t: np.ndarray, eta: np.ndarray, start: float, end: float) -> float:
    """The time mean of eta over [start, end] (trapezoids: samples may be unevenly spaced)."""
    inside = (t >= start) & (t <= end)
    if np.count_nonzero(inside) < 2:
        raise ValueError(f"fewer than two samples in {start:.3f}-{end:.3f} s")
    return float(np.trapezoid(eta[inside], t[inside]) / (t[inside][-1] - t[inside][0]))


@dataclass(frozen=True)
class GaugeLevel:
    steady_mm: float   # mean level above the still water over the steady window's whole periods
    periods: int
    start: float       # s, the steady window
    end: float
    last_mm: float     # over the record's last two periods


def gauge_mean_levels(run: Path, gauges: list[str]) -> dict[str, GaugeLevel]:
    """The mean levels of the named level gauges of a wave-tank run (its case.toml and fluid.h5)."""
    case = tomllib.loads((Path(run) / "case.toml").read_text())
    wave = wave_from_case(case)
    if wave is None:
        raise ValueError(f"{Path(run) / 'case.toml'}: no [wavemaker]")
    _, probes = read_fluid(Path(run) / "fluid.h5")
    levels = {}
    for name in gauges:
        x = gauge_x(case, name)
        if x is None or name not in probes:
            raise KeyError(f"{Path(run)}: no level gauge named {name!r}")
        t, level = probes[name][:, 0], probes[name][:, 1]
        start, end, periods = steady_window(float(t[-1]), wave, x)
        if periods < 1:
            raise ValueError(f"{Path(run)}: {name}: the record is too short for one steady period")
        levels[name] = GaugeLevel(1000 * (mean_over(t, level, start, end) - wave.depth), periods, start, end,
                                  1000 * (mean_over(t, level, float(t[-1]) - 2 * wave.period, float(t[-1])) - wave.depth))
    return levels
