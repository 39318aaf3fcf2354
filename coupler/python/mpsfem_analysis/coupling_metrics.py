"""Figures of merit of a coupled run, from its recorded interface data (interface.h5).

- energy_exchanged: the work the fluid's pressures did on the moving interface, summed
  over substeps with the kinematics the fluid was given, and the work the nodal loads did
  on the structure over its steps. A conservative coupling makes them equal; their
  difference is the energy the staggered scheme creates or destroys.
- position_jump: the largest gap between where the extrapolated kinematics put the points
  at a window's end and where the structure's answer puts them.

With implicit coupling only the accepted pass over each window counts (the recording holds
every pass; windows/iterations says which was the last).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np


@dataclass
class Recording:
    dt: float
    substeps: int
    ticks: np.ndarray         # structure result ticks [W+1]
    displacement: np.ndarray  # [W+1, m, 3]
    velocity: np.ndarray
    acceleration: np.ndarray
    force: np.ndarray         # [W, m, 3]
    jump: np.ndarray          # [W+1]
    iterations: np.ndarray    # [W+1] passes over each window (0 for the initial state)
    implicit: bool            # substeps followed the Hermite curve between window ends, not eq. 21
    fluid: dict[str, np.ndarray] | None  # per-substep data of the accepted passes, when recorded

    @staticmethod
    def read(path: Path) -> "Recording":
        with h5py.File(path, "r", swmr=True) as f:
            windows = f["windows/tick"].shape[0]
            fluid = None
            if "fluid/advance/velocity" in f:
                fluid = {k: f[k][()] for k in ("fluid/points/normal", "fluid/points/area", "mapping/node_of_point")}
                accepted = accepted_substeps(f, windows)
                fluid["fluid/advance/velocity"] = f["fluid/advance/velocity"][()][accepted]
                pressure = f["fluid/result/pressure"][()]  # a run that failed has one ADVANCE more than RESULTs
                fluid["fluid/result/pressure"] = pressure[accepted[: len(pressure)]]
            return Recording(
                dt=float(f.attrs["fluid_dt_ticks"]) * float(f.attrs["seconds_per_tick"]),
                substeps=int(f.attrs["substeps"]),
                ticks=f["structure/result/tick"][:windows],
                displacement=f["structure/result/displacement"][:windows],
                velocity=f["structure/result/velocity"][:windows],
                acceleration=f["structure/result/acceleration"][:windows],
                force=f["structure/advance/force"][: windows - 1],
                jump=f["windows/position_jump"][:windows],
                iterations=f["windows/iterations"][:windows],
                implicit=f.attrs.get("scheme", "staggered") == "implicit",
                fluid=fluid,
            )


def accepted_substeps(f: h5py.File, windows: int) -> np.ndarray:
    """Mask of the fluid/advance rows of each completed window's last pass."""
    window, iteration = f["fluid/advance/window"][()], f["fluid/advance/iter"][()]
    last = f["windows/iterations"][1:windows] - 1  # per completed window
    done = (window >= 1) & (window <= len(last))
    accepted = np.zeros(len(window), dtype=bool)
    accepted[done] = iteration[done] == last[window[done] - 1]
    return accepted


def substep_rotation(r: Recording, elapsed: np.ndarray) -> np.ndarray:
    """theta at each substep of each window [W, k, m], as the coupler computed it."""
    theta0, omega0 = r.displacement[:-1, None, :, 2], r.velocity[:-1, None, :, 2]
    t = elapsed[None, :, None]
    if not r.implicit:  # eq. 21
        return theta0 + t * omega0 + 0.5 * t**2 * r.acceleration[:-1, None, :, 2]
    window = r.dt * r.substeps  # Hermite to the accepted end state (within the tolerance of the iterate)
    s = t / window
    theta1, omega1 = r.displacement[1:, None, :, 2], r.velocity[1:, None, :, 2]
    return ((2 * s**3 - 3 * s**2 + 1) * theta0 + (s**3 - 2 * s**2 + s) * window * omega0
            + (3 * s**2 - 2 * s**3) * theta1 + (s**3 - s**2) * window * omega1)


def structure_work(r: Recording) -> float:
    """sum over steps of F_n . (y_{n+1} - y_n), moments times rotation increments included."""
    return float(np.sum(r.force * np.diff(r.displacement, axis=0)))


def fluid_work(r: Recording) -> float:
    """sum over substeps of dt * sum_j (-p_j A_j n_j) . v_j, with each normal turned by its node's
    substep rotation, as the coupler turned it."""
    if r.fluid is None:
        raise ValueError("the fluid's substeps are not in this record ([coupling] record = \"all\" is needed, and "
                         "`./mpsfem pack` leaves out their velocities: use the run's own record)")
    k, windows = r.substeps, r.force.shape[0]
    normal0 = r.fluid["fluid/points/normal"]
    area = r.fluid["fluid/points/area"]
    node = r.fluid["mapping/node_of_point"]
    velocity = r.fluid["fluid/advance/velocity"][: windows * k].reshape(windows, k, -1, 2)
    if np.isnan(velocity).any():
        raise ValueError("the record's substep velocities are NaN where the run went on from a pack (`./mpsfem pack` "
                         "leaves them out): the fluid-side energy needs the whole run's own record")
    pressure = r.fluid["fluid/result/pressure"][: windows * k].reshape(windows, k, -1)
    elapsed = np.arange(1, k + 1) * r.dt
    theta = substep_rotation(r, elapsed)[:, :, node]
    c, s = np.cos(theta), np.sin(theta)
    nx = c * normal0[:, 0] - s * normal0[:, 1]
    ny = s * normal0[:, 0] + c * normal0[:, 1]
    power = np.sum(-pressure * area * (nx * velocity[..., 0] + ny * velocity[..., 1]), axis=2)
    return float(np.sum(power) * r.dt)


def largest_motion_node(r: Recording) -> int:
    return int(np.argmax(np.max(np.linalg.norm(r.displacement[:, :, :2], axis=2), axis=0)))


def difference_against(r: Recording, reference: Recording, node: int) -> float:
    """Largest |d(t) - d_ref(t)| of the node's (u, v) at this run's window ends, relative to the
    reference's largest motion there."""
    common, here, there = np.intersect1d(r.ticks, reference.ticks, return_indices=True)
    d = r.displacement[here, node, :2] - reference.displacement[there, node, :2]
    scale = float(np.max(np.linalg.norm(reference.displacement[:, node, :2], axis=1)))
    return float(np.max(np.linalg.norm(d, axis=1)) / max(scale, 1e-300)) if len(common) else float("nan")
