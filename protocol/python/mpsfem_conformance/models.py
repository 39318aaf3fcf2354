"""What the suite sends and what it expects back, read from the conformance case it hands the participant."""

from __future__ import annotations

import math

import numpy as np


class SdofModel:
    """`[structure.sdof]`: a rigid body heaving on a spring-damper. The suite holds a constant total force on it
    (split over the nodes); the heave is the exact damped step response, to round-off, at every window."""

    kind = "sdof"

    def __init__(self, case: dict):
        sdof = case["structure"]["sdof"]
        self.mass, self.stiffness = float(sdof["mass"]), float(sdof["stiffness"])
        self.zeta = float(sdof.get("damping_ratio", 0.0))
        self.total = 0.01 * self.stiffness  # a static heave of 1 cm

    def force(self, t: float, nodes: np.ndarray, body: list[int]) -> np.ndarray:
        force = np.zeros((len(nodes), 3))
        force[:, 1] = self.total / len(nodes)
        return force

    def exact(self, t: float) -> tuple[float, float]:
        w0 = math.sqrt(self.stiffness / self.mass)
        wd = w0 * math.sqrt(1.0 - self.zeta**2)
        static, decay = self.total / self.stiffness, math.exp(-self.zeta * w0 * t)
        heave = static * (1.0 - decay * (math.cos(wd * t) + self.zeta * w0 / wd * math.sin(wd * t)))
        return heave, static * decay * w0**2 / wd * math.sin(wd * t)

    def judge(self, history: list[tuple[float, dict]], nodes: np.ndarray, body: list[int]) -> tuple[bool, str]:
        static, worst, where = self.total / self.stiffness, 0.0, 0.0
        for t, state in history:
            heave, rate = self.exact(t)
            d, v = state["displacement"], state["velocity"]
            error = max(np.max(np.abs(d[:, 1] - heave)), np.max(np.abs(d[:, [0, 2]])),
                        np.max(np.abs(v[:, 1] - rate)) * math.sqrt(self.mass / self.stiffness))
            if error > worst:
                worst, where = error, t
        ok = worst <= 1e-9 * static
        return ok, (f"{len(history)} windows of a constant {self.total:g} N/m: heave and its rate within "
                    f"{worst / static:.2e} of the exact step response (worst at t = {where:g} s; allowed 1e-9)")


class CantileverModel:
    """A `[[bodies]]` beam clamped at `start` and free at `end`: a uniform load q, ramped up over half the run and
    then held, as consistent nodal forces and moments; at the end the tip is at the static closed form."""

    kind = "cantilever"
    q = 100.0  # N/m, in +y

    def __init__(self, case: dict, end_s: float):
        body = next(b for b in case["bodies"] if b.get("flexible", False))
        beam, material = body["beam"], body["material"]
        if beam.get("start") != "clamped" or beam.get("end") != "free" or beam.get("supports"):
            raise ValueError("the suite knows the closed form of a cantilever only (beam.start clamped, end free)")
        self.start, self.end = np.array(body["start"], float), np.array(body["end"], float)
        self.length = float(np.linalg.norm(self.end - self.start))
        modulus = float(material["E"])
        if beam.get("plane") == "strain":
            modulus /= 1.0 - float(material["nu"]) ** 2
        self.bending = modulus * float(body["thickness"]) ** 3 / 12.0
        self.ramp = 0.5 * end_s
        axis = (self.end - self.start) / self.length
        self.normal = np.array([-axis[1], axis[0]])

    def force(self, t: float, nodes: np.ndarray, body: list[int]) -> np.ndarray:
        q = self.q * min(t / self.ramp, 1.0)
        force = np.zeros((len(nodes), 3))
        ours = [a for a in range(len(nodes)) if body[a] == 0]
        for a, b in zip(ours, ours[1:]):
            h = float(np.linalg.norm(nodes[b] - nodes[a]))
            force[[a, b], :2] += 0.5 * q * h * self.normal
            force[a, 2] += q * h * h / 12.0
            force[b, 2] -= q * h * h / 12.0
        return force

    def judge(self, history: list[tuple[float, dict]], nodes: np.ndarray, body: list[int]) -> tuple[bool, str]:
        tip = int(np.argmax(np.linalg.norm(nodes - self.start, axis=1) * (np.array(body) == 0)))
        d = history[-1][1]["displacement"][tip]
        w = self.q * self.length**4 / (8.0 * self.bending)
        theta = self.q * self.length**3 / (6.0 * self.bending)
        deflection = float(d[:2] @ self.normal)
        errors = abs(deflection / w - 1.0), abs(d[2] / theta - 1.0)
        ok = max(errors) <= 5e-3
        return ok, (f"tip after the slow load q = {self.q:g} N/m: deflection {deflection:.6g} m against "
                    f"q L^4/(8EI) = {w:.6g} ({errors[0]:+.2e}), rotation {d[2]:.6g} rad against q L^3/(6EI) = "
                    f"{theta:.6g} ({errors[1]:+.2e}); allowed 5e-3")


def structure_model(case: dict, end_s: float):
    if "sdof" in case.get("structure", {}):
        return SdofModel(case)
    return CantileverModel(case, end_s)


class HeaveMotion:
    """A prescribed motion for a fluid's points: all of them heave by y = A (1 - cos 2 pi f t), starting at rest."""

    def __init__(self, amplitude: float = 1e-3, frequency: float = 5.0):
        self.amplitude, self.frequency = amplitude, frequency

    def at(self, t: float, reference: np.ndarray, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        w = 2.0 * math.pi * self.frequency
        position, velocity = reference.copy(), np.zeros_like(reference)
        position[:, 1] += scale * self.amplitude * (1.0 - math.cos(w * t))
        velocity[:, 1] = scale * self.amplitude * w * math.sin(w * t)
        return position, velocity
