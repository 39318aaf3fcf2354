"""DIR/structure.h5 in fem-beam's layout (structure-fem/src/structure_output.cpp): attributes solver, mode, bodies;
structure/nodes/{position,body}; then one row per accepted step (row 0: t = 0) of structure/{time,tick,displacement,
velocity,acceleration,load}, structure/energy/{kinetic,strain,damping,external,stabilisation,stabilisation_force,
balance_error} and structure/newton_iterations. SWMR, flushed after every row, so a killed run stays readable
(h5py.File(path, "r", swmr=True)); every row is a restart point."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from mpsfem_protocol import SECONDS_PER_TICK

from .model import BeamModel, Energies, OpenSeesBeams

SCALARS = ("time", "energy/kinetic", "energy/strain", "energy/damping", "energy/external", "energy/stabilisation",
           "energy/balance_error")
INTEGERS = ("tick", "newton_iterations")
NODAL = ("displacement", "velocity", "acceleration", "load", "energy/stabilisation_force")


@dataclass
class Row:
    tick: int
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    load: np.ndarray  # external, without self weight
    energies: Energies
    balance_error: float
    newton_iterations: int

    @classmethod
    def of(cls, tick: int, solver: OpenSeesBeams, load: np.ndarray, iterations: int) -> "Row":
        return cls(tick, solver.displacement.copy(), solver.velocity.copy(), solver.acceleration.copy(),
                   np.asarray(load, float).reshape(-1).copy(), Energies(**vars(solver.energies)), solver.balance_error,
                   iterations)


class StructureOutput:
    def __init__(self, file: Path, model: BeamModel, mode: str):
        m = model.nodes
        self.nodes = m
        self.file = h5py.File(file, "w", libver="latest")
        f = self.file
        for name, value in (("solver", "opensees"), ("mode", mode), ("bodies", ",".join(b.name for b in model.bodies))):
            data = value.encode()  # fixed-length UTF-8, as fem-beam's H5Series writes its attributes
            f.attrs.create(name, np.bytes_(data), dtype=h5py.string_dtype("utf-8", max(len(data), 1)))
        f.create_dataset("structure/nodes/position", data=model.positions.astype("<f8"))
        f.create_dataset("structure/nodes/body", data=np.array(model.node_body, "<i8"))
        for name in SCALARS:
            f.create_dataset(f"structure/{name}", (0,), "<f8", maxshape=(None,), chunks=(1024,))
        for name in INTEGERS:
            f.create_dataset(f"structure/{name}", (0,), "<i8", maxshape=(None,), chunks=(1024,))
        for name in NODAL:
            f.create_dataset(f"structure/{name}", (0, m, 3), "<f8", maxshape=(None, m, 3),
                             chunks=(max(1, 8192 // (3 * m)), m, 3))
        f.swmr_mode = True

    def _append(self, name: str, value) -> None:
        d = self.file[f"structure/{name}"]
        d.resize(d.shape[0] + 1, axis=0)
        d[-1] = value

    def write(self, row: Row) -> None:
        e = row.energies
        values = {"time": row.tick * SECONDS_PER_TICK, "tick": row.tick, "displacement": row.displacement.reshape(-1, 3),
                  "velocity": row.velocity.reshape(-1, 3), "acceleration": row.acceleration.reshape(-1, 3),
                  "load": row.load.reshape(-1, 3), "energy/kinetic": e.kinetic, "energy/strain": e.strain,
                  "energy/damping": e.damping, "energy/external": e.external, "energy/stabilisation": e.stabilisation,
                  "energy/stabilisation_force": np.zeros((self.nodes, 3)), "energy/balance_error": row.balance_error,
                  "newton_iterations": row.newton_iterations}
        for name, value in values.items():
            self._append(name, value)
        self.file.flush()

    def carry_until(self, earlier: Path, tick: int) -> None:
        """A resumed run: the rows of an earlier file up to `tick`."""
        with h5py.File(earlier, "r") as g:
            keep = int(np.count_nonzero(g["structure/tick"][()] <= tick))
            for name in (*SCALARS, *INTEGERS, *NODAL):
                src, dst = g[f"structure/{name}"], self.file[f"structure/{name}"]
                dst.resize(keep, axis=0)
                dst[...] = src[:keep]
        self.file.flush()

    def close(self) -> None:
        if self.file.id.valid:
            self.file.close()


def read_resume_point(file: Path, tick: int, nodes: int) -> dict:
    with h5py.File(file, "r") as f:
        ticks = f["structure/tick"][()]
        rows = np.nonzero(ticks == tick)[0]
        if rows.size == 0:
            raise RuntimeError(f"{file}: no row at tick {tick} (t = {tick * SECONDS_PER_TICK} s) to resume from")
        row = int(rows[0])
        point = {}
        for name in ("displacement", "velocity", "acceleration", "load"):
            d = f[f"structure/{name}"]
            if d.shape[1:] != (nodes, 3):
                raise RuntimeError(f"{file}: structure/{name}: expected [rows, {nodes}, 3]")
            point[name] = d[row].reshape(-1)
        e = {k: float(f[f"structure/energy/{k}"][row]) for k in ("kinetic", "strain", "damping", "external",
                                                                     "stabilisation")}
        point["energies"] = Energies(**e)
        point["initial_energy"] = float(f["structure/energy/kinetic"][0] + f["structure/energy/strain"][0])
    return point
