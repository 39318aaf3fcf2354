"""The beams in OpenSees (openseespy): elasticBeamColumn elements with a Linear or Corotational geometric
transformation, consistent mass (-cMass, no rotary inertia), Rayleigh damping per body (region -rayleigh: the
stiffness part on a linear body's stiffness, and on a corotational body's current tangent, so that, as in fem-beam, a
rigid rotation is not damped), Newmark, supports by fix. Nodal state in full
node-major arrays of [m, 3] (u, v, theta), as the protocol and structure.h5 have them.

The integrator's whole state is the nodal (displacement, velocity, acceleration): elastic elements keep no history
(the corotational transformation recomputes its basic deformations from the nodes). So `checkpoint` copies those
arrays and the energy account, and `restore` sets them back into the nodes (setNodeDisp/Vel/Accel -commit) and
builds the analysis anew, whose Newmark integrator reads its U, Udot, Udotdot from the committed nodal state.
The energy account (kinetic, strain, external work) is kept here in numpy from the same element matrices as
structure-fem's (structure-fem/src/beam_element.cpp, energy.cpp); the damping work from the damping forces OpenSees
applied (the elements' rayleighForces), trapezoidal over each step as the external work.
"""

from __future__ import annotations

import math
import os
import sys
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from .case import Body, StructureCase


@contextmanager
def _quiet():
    """OpenSees prints banners and warnings on stdout (file descriptor 1): keep them on stderr."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


with _quiet():
    import openseespy.opensees as ops


class EnergyGrowth(RuntimeError):
    """The guard on the structure's energy (fem-beam's check_energy_growth, structure-fem/src/energy.cpp)."""


def balance_error(e: "Energies", initial_energy: float) -> float:
    """kinetic + strain + damped - work - stabilisation - initial: zero up to round-off when the account is exact."""
    return e.kinetic + e.strain + e.damping - e.external - e.stabilisation - initial_energy


def check_energy_growth(e: "Energies", initial_energy: float, limit: float) -> None:
    """Raises EnergyGrowth where the energy held beyond what the loads put in exceeds `limit` of the energy moved."""
    moved = max(abs(e.external), e.kinetic + e.strain, e.damping, abs(e.stabilisation), abs(initial_energy))
    growth = balance_error(e, initial_energy)
    if growth <= limit * moved + 1e-12:  # the floor: round-off at rest
        return
    raise EnergyGrowth(
        f"the energy of the structure grew {growth:.4g} J/m beyond what its loads put in (kinetic {e.kinetic:.4g} + "
        f"strain {e.strain:.4g} + damped {e.damping:.4g} - work {e.external:.4g} - stabilisation {e.stabilisation:.4g} "
        f"- initial {initial_energy:.4g}), {100 * growth / max(moved, 1e-300):.3g}% of the energy moved ({moved:.4g} "
        f"J/m), above the {100 * limit:g}% of [structure] energy_growth_limit: the time integration is creating "
        "energy; a smaller [time] dt or [coupling] substeps may help")


class StepError(RuntimeError):
    """OpenSees could not take a step (Newton did not converge)."""


def _rotation(c: float, s: float) -> np.ndarray:
    T = np.zeros((6, 6))
    R = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    T[:3, :3] = R
    T[3:, 3:] = R
    return T


def _local_stiffness(EA: float, EI: float, L: float) -> np.ndarray:
    a, b = EA / L, EI / L**3
    return np.array([
        [a, 0, 0, -a, 0, 0],
        [0, 12 * b, 6 * L * b, 0, -12 * b, 6 * L * b],
        [0, 6 * L * b, 4 * L * L * b, 0, -6 * L * b, 2 * L * L * b],
        [-a, 0, 0, a, 0, 0],
        [0, -12 * b, -6 * L * b, 0, 12 * b, -6 * L * b],
        [0, 6 * L * b, 2 * L * L * b, 0, -6 * L * b, 4 * L * L * b]])


def _local_mass(rhoA: float, L: float) -> np.ndarray:
    a, b = rhoA * L / 6.0, rhoA * L / 420.0
    return np.array([
        [2 * a, 0, 0, a, 0, 0],
        [0, 156 * b, 22 * L * b, 0, 54 * b, -13 * L * b],
        [0, 22 * L * b, 4 * L * L * b, 0, 13 * L * b, -3 * L * L * b],
        [a, 0, 0, 2 * a, 0, 0],
        [0, 54 * b, 13 * L * b, 0, 156 * b, -22 * L * b],
        [0, -13 * L * b, -3 * L * L * b, 0, -22 * L * b, 4 * L * L * b]])


@dataclass
class Element:
    nodes: tuple[int, int]
    body: int
    EA: float
    EI: float
    rhoA: float
    start: np.ndarray
    end: np.ndarray

    @property
    def dofs(self) -> np.ndarray:
        return np.r_[3 * self.nodes[0]:3 * self.nodes[0] + 3, 3 * self.nodes[1]:3 * self.nodes[1] + 3]

    def transform(self) -> np.ndarray:
        d = self.end - self.start
        L = float(np.linalg.norm(d))
        return _rotation(d[0] / L, d[1] / L)

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    def stiffness(self) -> np.ndarray:
        T = self.transform()
        return T.T @ _local_stiffness(self.EA, self.EI, self.length) @ T

    def mass(self, rhoA: float | None = None) -> np.ndarray:
        T = self.transform()
        return T.T @ _local_mass(self.rhoA if rhoA is None else rhoA, self.length) @ T

    def corotational_strain_energy(self, d: np.ndarray) -> float:
        # As structure-fem's corotational_response (beam_element.cpp).
        ref = self.end - self.start
        L0 = float(np.linalg.norm(ref))
        chord = ref + np.array([d[3] - d[0], d[4] - d[1]])
        L = float(np.linalg.norm(chord))
        rigid = math.atan2(ref[0] * chord[1] - ref[1] * chord[0], float(ref @ chord))
        stretch = (float(chord @ chord) - L0 * L0) / (L + L0)
        t1 = math.remainder(d[2] - rigid, 2 * math.pi)
        t2 = math.remainder(d[5] - rigid, 2 * math.pi)
        N = self.EA / L0 * stretch
        M1 = self.EI / L0 * (4 * t1 + 2 * t2)
        M2 = self.EI / L0 * (2 * t1 + 4 * t2)
        return 0.5 * N * stretch + 0.5 * (M1 * t1 + M2 * t2)


@dataclass
class Energies:
    kinetic: float = 0.0
    strain: float = 0.0
    damping: float = 0.0
    external: float = 0.0
    stabilisation: float = 0.0  # no added mass here: always 0


@dataclass
class Checkpoint:
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    force: np.ndarray  # the reduced-equivalent external force of the last step (gravity included)
    energies: Energies
    initial_energy: float
    damping_force: np.ndarray  # the damping force at the checkpoint's state, for the next step's damping work


class BeamModel:
    """The bodies' nodes and elements, in the order fem-beam numbers them (bodies in case order, each from
    `start` to `end`)."""

    def __init__(self, case: StructureCase):
        self.case = case
        self.bodies: list[Body] = case.bodies
        positions, node_body, self.first_node = [], [], []
        self.elements: list[Element] = []
        self.fixed: list[tuple[int, tuple[int, int, int]]] = []  # (node, fix flags u, v, theta)
        for b, body in enumerate(self.bodies):
            first = len(positions)
            self.first_node.append(first)
            start, end = np.array(body.start), np.array(body.end)
            for i in range(body.elements + 1):
                s = i / body.elements
                positions.append((1.0 - s) * start + s * end)
                node_body.append(b)
            E, t = body.modulus, body.thickness
            for e in range(body.elements):
                self.elements.append(Element((first + e, first + e + 1), b, E * t, E * t**3 / 12.0,
                                             body.density * t, positions[first + e], positions[first + e + 1]))
            axis = (end - start) / np.linalg.norm(end - start)
            flags: dict[int, list[int]] = {}
            for node, kind in body.supports:
                f = flags.setdefault(first + node, [0, 0, 0])
                if kind == "clamped":
                    f[:] = [1, 1, 1]
                elif kind == "pinned":
                    f[0] = f[1] = 1
                elif kind == "roller":  # the normal translation fixed (the beam lies along x or y: case.py)
                    f[1 if axis[1] == 0.0 else 0] = 1
            self.fixed += [(n, tuple(f)) for n, f in sorted(flags.items())]
        self.positions = np.array(positions)
        self.node_body = node_body
        self.nodes = len(positions)
        n = 3 * self.nodes
        self.free = np.ones(n, bool)
        for node, f in self.fixed:
            for k in range(3):
                if f[k]:
                    self.free[3 * node + k] = False
        self.M = np.zeros((n, n))
        self.K = np.zeros((n, n))
        for e in self.elements:
            me, ke = e.mass(), e.stiffness()
            body = self.bodies[e.body]
            ix = np.ix_(e.dofs, e.dofs)
            self.M[ix] += me
            self.K[ix] += ke
        self.gravity_load = self.uniform_load(None, np.array(case.gravity), self_weight=True)

    @property
    def nonlinear(self) -> bool:
        return any(b.nonlinear for b in self.bodies)

    def uniform_load(self, body: int | None, q: np.ndarray, self_weight: bool = False) -> np.ndarray:
        """Consistent nodal loads of a uniform line load q (global, per unit length); with self_weight, q is g
        and each element's load is rho A g."""
        load = np.zeros(3 * self.nodes)
        translation = np.array([q[0], q[1], 0.0, q[0], q[1], 0.0])
        for e in self.elements:
            if body is not None and e.body != body:
                continue
            load[e.dofs] += e.mass(e.rhoA if self_weight else 1.0) @ translation
        return load

    def strain_energy(self, y: np.ndarray) -> float:
        total = 0.0
        for e in self.elements:
            d = y[e.dofs]
            if self.bodies[e.body].nonlinear:
                total += e.corotational_strain_energy(d)
            else:
                total += 0.5 * d @ e.stiffness() @ d
        return total


class OpenSeesBeams:
    """One OpenSees domain holding the beams (openseespy has one domain per process)."""

    LOAD_SERIES, LOAD_PATTERN = 1, 1

    def __init__(self, case: StructureCase):
        self.case = case
        self.model = BeamModel(case)
        self._build()
        n = 3 * self.model.nodes
        self.displacement, self.velocity, self.acceleration = np.zeros(n), np.zeros(n), np.zeros(n)
        self.force = np.zeros(n)
        self.energies = Energies()
        self.initial_energy = 0.0
        self.dt: float | None = None
        self.iterations = 0
        self._pattern = False

    def _build(self) -> None:
        m = self.model
        with _quiet():
            ops.wipe()
            ops.model("basic", "-ndm", 2, "-ndf", 3)
            for i, (x, y) in enumerate(m.positions):
                ops.node(i + 1, float(x), float(y))
            for node, flags in m.fixed:
                ops.fix(node + 1, *flags)
            for b, body in enumerate(m.bodies):
                ops.geomTransf("Corotational" if body.nonlinear else "Linear", b + 1)
            for k, e in enumerate(m.elements):
                # A = EA / E, I = EI / E with E = 1: the section as fem-beam's (EA, EI, rho A).
                ops.element("elasticBeamColumn", k + 1, e.nodes[0] + 1, e.nodes[1] + 1, e.EA, 1.0, e.EI, e.body + 1,
                            "-mass", e.rhoA, "-cMass")
            for b, body in enumerate(m.bodies):
                if body.alpha1 or body.alpha2:
                    tags = [k + 1 for k, e in enumerate(m.elements) if e.body == b]
                    # alphaM, betaK (current tangent), betaKinit (reference stiffness), betaKcomm. A corotational
                    # tangent has the rigid motions in its null space up to the geometric stiffness (axial force
                    # times rotation rate): the rigid rotation is left nearly undamped. A beam in strong compression
                    # would see that geometric part as a negative damping.
                    current, reference = (body.alpha2, 0.0) if body.nonlinear else (0.0, body.alpha2)
                    ops.region(b + 1, "-ele", *tags, "-rayleigh", body.alpha1, current, reference, 0.0)
            ops.timeSeries("Constant", self.LOAD_SERIES)

    # ---- state ----------------------------------------------------------------------------------------------
    def _set_nodes(self, y: np.ndarray, v: np.ndarray, a: np.ndarray) -> None:
        with _quiet():
            for i in range(self.model.nodes):
                for k in range(3):
                    ops.setNodeDisp(i + 1, k + 1, float(y[3 * i + k]), "-commit")
                    ops.setNodeVel(i + 1, k + 1, float(v[3 * i + k]), "-commit")
                    ops.setNodeAccel(i + 1, k + 1, float(a[3 * i + k]), "-commit")

    def _read_nodes(self) -> None:
        n = self.model.nodes
        self.displacement = np.array([ops.nodeDisp(i + 1, k + 1) for i in range(n) for k in range(3)])
        self.velocity = np.array([ops.nodeVel(i + 1, k + 1) for i in range(n) for k in range(3)])
        self.acceleration = np.array([ops.nodeAccel(i + 1, k + 1) for i in range(n) for k in range(3)])

    def _damping_force(self) -> np.ndarray:
        """The nodal damping forces OpenSees applies at its current state (zero at fixed dofs: reactions)."""
        force = np.zeros(3 * self.model.nodes)
        if any(b.alpha1 or b.alpha2 for b in self.model.bodies):
            for k, e in enumerate(self.model.elements):
                force[e.dofs] += ops.eleResponse(k + 1, "rayleighForces")
        return np.where(self.model.free, force, 0.0)

    def _analysis(self) -> None:
        c = self.case
        with _quiet():
            ops.wipeAnalysis()
            ops.constraints("Plain")
            ops.numberer("RCM")
            ops.system("BandGeneral")
            # Newton stops when the correction is below tolerance x the model's size (the displacement scale).
            size = max(float(np.ptp(self.model.positions, axis=0).max()), max(e.length for e in self.model.elements))
            ops.test("NormDispIncr", c.tolerance * size, c.max_iterations, 0)
            ops.algorithm("Newton" if self.model.nonlinear else "Linear")
            ops.integrator("Newmark", c.gamma, c.beta)
            ops.analysis("Transient")

    def _apply(self, force: np.ndarray) -> None:
        with _quiet():
            if self._pattern:
                ops.remove("loadPattern", self.LOAD_PATTERN)
            ops.pattern("Plain", self.LOAD_PATTERN, self.LOAD_SERIES)
            for i in range(self.model.nodes):
                f = force[3 * i:3 * i + 3]
                if np.any(f != 0.0):
                    ops.load(i + 1, *map(float, f))
        self._pattern = True

    def total_force(self, external: np.ndarray) -> np.ndarray:
        """The load the equations see: external + self weight, zero at fixed dofs (reactions)."""
        f = np.asarray(external, float).reshape(-1) + self.model.gravity_load
        return np.where(self.model.free, f, 0.0)

    def start(self, dt: float, external: np.ndarray) -> None:
        """At rest and undeformed at t = 0; the acceleration balances the load, M a0 = F (as fem-beam)."""
        free = self.model.free
        force = self.total_force(external)
        a = np.zeros(3 * self.model.nodes)
        a[free] = np.linalg.solve(self.model.M[np.ix_(free, free)], force[free])
        self.displacement, self.velocity, self.acceleration = np.zeros_like(a), np.zeros_like(a), a
        self.force = force
        self.energies = Energies()
        self._measure()
        self.initial_energy = self.energies.kinetic + self.energies.strain
        self.damping_force = np.zeros_like(a)
        self._set_nodes(self.displacement, self.velocity, self.acceleration)
        self.dt = dt
        self._analysis()

    def resume(self, dt: float, y, v, a, external, energies: Energies, initial_energy: float) -> None:
        self.displacement, self.velocity, self.acceleration = (np.asarray(x, float).reshape(-1).copy() for x in (y, v, a))
        self.force = self.total_force(external)
        self.energies = Energies(**vars(energies))
        self._measure()
        self.initial_energy = initial_energy
        self._set_nodes(self.displacement, self.velocity, self.acceleration)
        # The elements' tangent is that of their last update, before the nodes were set: a corotational body's
        # first damping work after a resume is booked on it.
        self.damping_force = self._damping_force()
        self.dt = dt
        self._analysis()

    def _measure(self) -> None:
        v = self.velocity
        self.energies.kinetic = 0.5 * float(v @ self.model.M @ v)
        self.energies.strain = self.model.strain_energy(self.displacement)

    def advance(self, dt: float, external: np.ndarray) -> int:
        """One Newmark step of size dt ending under `external` (full nodal, without self weight). Returns the
        Newton iterations."""
        if self.dt is None:
            raise RuntimeError("advance before start")
        force = self.total_force(external)
        if not np.all(np.isfinite(force)):
            raise StepError("the load is not finite")
        previous = (self.displacement, self.velocity, self.force)
        self._apply(force)
        self.dt = dt
        with _quiet():
            code = ops.analyze(1, float(dt))
            iterations = ops.testIter()
        if code != 0:
            raise StepError(f"OpenSees Newmark step failed (code {code}): Newton did not converge in "
                            f"{self.case.max_iterations} iterations")
        self._read_nodes()
        if not (np.all(np.isfinite(self.displacement)) and np.all(np.isfinite(self.acceleration))):
            raise StepError("the step's answer is not finite")
        y0, v0, f0 = previous
        dy = self.displacement - y0
        self.energies.external += 0.5 * float(dy @ (f0 + force))
        damping_force = self._damping_force()
        self.energies.damping += 0.5 * float(dy @ (self.damping_force + damping_force))
        self.damping_force = damping_force
        self.force = force
        self._measure()
        check_energy_growth(self.energies, self.initial_energy, self.case.energy_growth_limit)
        self.iterations = iterations if self.model.nonlinear else 0
        return self.iterations

    @property
    def balance_error(self) -> float:
        return balance_error(self.energies, self.initial_energy)

    def checkpoint(self) -> Checkpoint:
        return Checkpoint(self.displacement.copy(), self.velocity.copy(), self.acceleration.copy(), self.force.copy(),
                          Energies(**vars(self.energies)), self.initial_energy, self.damping_force.copy())

    def restore(self, c: Checkpoint) -> None:
        self.displacement, self.velocity, self.acceleration = c.displacement.copy(), c.velocity.copy(), c.acceleration.copy()
        self.force = c.force.copy()
        self.energies = Energies(**vars(c.energies))
        self.initial_energy = c.initial_energy
        self.damping_force = c.damping_force.copy()
        self._set_nodes(self.displacement, self.velocity, self.acceleration)
        self._analysis()

    # ---- static (tests: the elastica) -----------------------------------------------------------------------
    def solve_static(self, external: np.ndarray, steps: int = 10) -> np.ndarray:
        """Static equilibrium under `external` (+ self weight), in `steps` equal load increments with Newton."""
        force = self.total_force(external)
        with _quiet():
            if self._pattern:
                ops.remove("loadPattern", self.LOAD_PATTERN)
            ops.timeSeries("Linear", 2)
            ops.pattern("Plain", self.LOAD_PATTERN, 2)
            for i in range(self.model.nodes):
                f = force[3 * i:3 * i + 3]
                if np.any(f != 0.0):
                    ops.load(i + 1, *map(float, f))
            self._pattern = True
            ops.wipeAnalysis()
            ops.constraints("Plain")
            ops.numberer("RCM")
            ops.system("BandGeneral")
            ops.test("NormDispIncr", 1e-12, 50, 0)
            ops.algorithm("Newton")
            ops.integrator("LoadControl", 1.0 / steps)
            ops.analysis("Static")
            code = ops.analyze(steps)
        if code != 0:
            raise StepError(f"static analysis failed (code {code})")
        n = self.model.nodes
        return np.array([ops.nodeDisp(i + 1, k + 1) for i in range(n) for k in range(3)])
