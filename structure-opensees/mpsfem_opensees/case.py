"""The case keys the opensees structure reads (structure-opensees/CASE.md): the same keys as fem-beam
(structure-fem/CASE.md) where they mean the same thing; a key it cannot honour is an error naming the file and key."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

SUPPORTS = ("clamped", "pinned", "roller", "free")
STRUCTURE_KEYS = ("solver", "newmark_beta", "newmark_gamma", "tolerance", "max_iterations", "energy_growth_limit",
                  "gravity", "load")
MATERIAL_KEYS = ("E", "nu", "density")
BEAM_KEYS = ("elements", "start", "end", "nonlinear", "plane", "alpha1", "alpha2", "damping_ratios",
             "damping_frequencies", "supports")
# fem-beam keys this participant does not honour: an error, not ignored.
UNSUPPORTED_BEAM_KEYS = {
    "added_mass": "not supported by the opensees structure (no added-mass stabilisation of its own); the coupler's "
                  "works with any structure: [coupling.implicit] added_mass",
    "added_mass_direction": "not supported by the opensees structure (it has no added_mass)",
}
LOAD_KEYS = ("type", "body", "q", "node", "force", "moment", "time", "ramp_time", "frequency")


class CaseError(Exception):
    """A case this structure cannot run; the message names the file and key."""


@dataclass
class Body:
    name: str
    start: tuple[float, float]
    end: tuple[float, float]
    thickness: float
    E: float
    nu: float
    density: float
    elements: int
    supports: list[tuple[int, str]]  # (node index along the body, type), free ones left out
    plane: str
    nonlinear: bool = False
    alpha1: float = 0.0  # Rayleigh C = alpha1 M + alpha2 K
    alpha2: float = 0.0

    @property
    def modulus(self) -> float:
        return self.E / (1.0 - self.nu**2) if self.plane == "strain" else self.E


@dataclass
class Load:
    kind: str  # "uniform" or "point"
    body: int
    q: tuple[float, float] = (0.0, 0.0)
    node: int = 0
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    time: str = "constant"
    ramp_time: float = 0.0
    frequency: float = 0.0

    def factor(self, t: float) -> float:
        if self.time == "ramp":
            return min(t / self.ramp_time, 1.0)
        if self.time == "sine":
            return math.sin(2.0 * math.pi * self.frequency * t)
        return 1.0


@dataclass
class StructureCase:
    bodies: list[Body]
    beta: float = 0.25
    gamma: float = 0.5
    tolerance: float = 1e-8
    max_iterations: int = 30
    energy_growth_limit: float = 0.01  # the energy guard, as fem-beam's (model.py: check_energy_growth)
    gravity: tuple[float, float] = (0.0, 0.0)
    load: Load | None = None
    end: float | None = None  # [time], standalone runs
    dt: float | None = None
    source: dict = field(default_factory=dict)


class _Reader:
    def __init__(self, file: Path):
        self.file = file

    def fail(self, path: str, reason: str) -> None:
        raise CaseError(f"{self.file.name}: {path}: {reason}")

    def only(self, table: dict, path: str, known) -> None:
        for key in table:
            if key not in known:
                self.fail(f"{path}.{key}", f"unknown key (this section reads: {', '.join(known)})")

    def number(self, table: dict, path: str, key: str, default=None, low=None, high=None, positive=False,
               open_high=False) -> float:
        if key not in table:
            if default is None:
                self.fail(f"{path}.{key}", "missing")
            return default
        value = table[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(f"{path}.{key}", f"= {value!r}: expected a finite number")
        if positive and not value > 0:
            self.fail(f"{path}.{key}", f"= {value}: must be > 0")
        if low is not None and value < low:
            self.fail(f"{path}.{key}", f"= {value}: must be >= {low}")
        if high is not None and (value >= high if open_high else value > high):
            self.fail(f"{path}.{key}", f"= {value}: must be {'<' if open_high else '<='} {high}")
        return float(value)

    def integer(self, table: dict, path: str, key: str, default=None, low=None, high=None) -> int:
        if key not in table:
            if default is None:
                self.fail(f"{path}.{key}", "missing")
            return default
        value = table[key]
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(f"{path}.{key}", f"= {value!r}: expected an integer")
        if (low is not None and value < low) or (high is not None and value > high):
            self.fail(f"{path}.{key}", f"= {value}: must be in [{low}, {high}]")
        return value

    def numbers(self, table: dict, path: str, key: str, count: int) -> tuple[float, ...]:
        value = table.get(key)
        if value is None:
            self.fail(f"{path}.{key}", "missing")
        if not (isinstance(value, list) and len(value) == count and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)):
            self.fail(f"{path}.{key}", f"= {value!r}: expected {count} finite numbers")
        return tuple(float(v) for v in value)

    def text(self, table: dict, path: str, key: str, choices, default=None) -> str:
        if key not in table:
            if default is None:
                self.fail(f"{path}.{key}", f"missing (one of {', '.join(choices)})")
            return default
        value = table[key]
        if value not in choices:
            self.fail(f"{path}.{key}", f"= {value!r}: expected one of {', '.join(choices)}")
        return value

    def flag(self, table: dict, path: str, key: str, default: bool) -> bool:
        value = table.get(key, default)
        if not isinstance(value, bool):
            self.fail(f"{path}.{key}", f"= {value!r}: expected true or false")
        return value


def rayleigh_from_ratios(z1: float, z2: float, f1: float, f2: float) -> tuple[float, float]:
    """alpha1, alpha2 from z = alpha1 / (2 w) + alpha2 w / 2 at two frequencies (as structure-fem/src/damping.cpp)."""
    w1, w2 = 2.0 * math.pi * f1, 2.0 * math.pi * f2
    det = (w2 / w1 - w1 / w2) / 4.0
    return (z1 * w2 / 2.0 - z2 * w1 / 2.0) / det, (z2 / (2.0 * w1) - z1 / (2.0 * w2)) / det


def _body(r: _Reader, b: dict, path: str) -> Body:
    name = b.get("name")
    if not isinstance(name, str) or not name:
        r.fail(f"{path}.name", "missing (a flexible body needs a name)")
    start, end = r.numbers(b, path, "start", 2), r.numbers(b, path, "end", 2)
    if start == end:
        r.fail(f"{path}.end", "equals start: a beam needs a length")
    thickness = r.number(b, path, "thickness", positive=True)
    material = b.get("material")
    if not isinstance(material, dict):
        r.fail(f"{path}.material", "missing")
    mpath = f"{path}.material"
    r.only(material, mpath, MATERIAL_KEYS)
    E = r.number(material, mpath, "E", positive=True)
    nu = r.number(material, mpath, "nu", low=0.0, high=0.5, open_high=True)
    density = r.number(material, mpath, "density", positive=True)
    beam = b.get("beam")
    if not isinstance(beam, dict):
        r.fail(f"{path}.beam", "missing")
    bpath = f"{path}.beam"
    for key, why in UNSUPPORTED_BEAM_KEYS.items():
        if key in beam:
            r.fail(f"{bpath}.{key}", why)
    r.only(beam, bpath, BEAM_KEYS)
    elements = r.integer(beam, bpath, "elements", low=1)
    supports = [(0, r.text(beam, bpath, "start", SUPPORTS)), (elements, r.text(beam, bpath, "end", SUPPORTS))]
    extra = beam.get("supports", [])
    if not isinstance(extra, list):
        r.fail(f"{bpath}.supports", "expected [[bodies.beam.supports]] tables")
    for i, s in enumerate(extra):
        spath = f"{bpath}.supports[{i}]"
        if not isinstance(s, dict):
            r.fail(spath, "expected a table with node and type")
        r.only(s, spath, ("node", "type"))
        supports.append((r.integer(s, spath, "node", low=0, high=elements), r.text(s, spath, "type", SUPPORTS)))
    axis = (end[0] - start[0], end[1] - start[1])
    if any(t == "roller" for _, t in supports) and not (axis[0] == 0.0 or axis[1] == 0.0):
        r.fail(f"{bpath}.start" if supports[0][1] == "roller" else f"{bpath}.end"
               if supports[1][1] == "roller" else f"{bpath}.supports",
               "\"roller\" is supported only on a beam along x or y (OpenSees fix on the normal translation); "
               "this beam is inclined")
    nonlinear = r.flag(beam, bpath, "nonlinear", False)
    plane = r.text(beam, bpath, "plane", ("stress", "strain"))
    by_coefficients = "alpha1" in beam or "alpha2" in beam
    by_ratios = "damping_ratios" in beam or "damping_frequencies" in beam
    if by_coefficients and by_ratios:
        r.fail(f"{bpath}.{'damping_ratios' if 'damping_ratios' in beam else 'damping_frequencies'}",
               "give either alpha1/alpha2 or damping_ratios/damping_frequencies, not both")
    if by_ratios:
        z = r.numbers(beam, bpath, "damping_ratios", 2)
        f = r.numbers(beam, bpath, "damping_frequencies", 2)
        if not all(0.0 <= v < 1.0 for v in z):
            r.fail(f"{bpath}.damping_ratios", f"= {list(z)}: each must be in [0, 1)")
        if not all(v > 0.0 for v in f):
            r.fail(f"{bpath}.damping_frequencies", f"= {list(f)}: must be > 0")
        if f[0] == f[1]:
            r.fail(f"{bpath}.damping_frequencies", "the two frequencies must differ")
        alpha1, alpha2 = rayleigh_from_ratios(z[0], z[1], f[0], f[1])
        if alpha1 < 0.0 or alpha2 < 0.0:
            r.fail(f"{bpath}.damping_ratios",
                   f"these ratios need a negative Rayleigh coefficient (alpha1 = {alpha1}, alpha2 = {alpha2})")
    else:
        alpha1 = r.number(beam, bpath, "alpha1", 0.0, low=0.0)
        alpha2 = r.number(beam, bpath, "alpha2", 0.0, low=0.0)
    return Body(name, start, end, thickness, E, nu, density, elements,
                [(n, t) for n, t in supports if t != "free"], plane, nonlinear, alpha1, alpha2)


def _load(r: _Reader, load: dict, bodies: list[Body]) -> Load:
    path = "structure.load"
    r.only(load, path, LOAD_KEYS)
    names = [b.name for b in bodies]
    body = names.index(r.text(load, path, "body", names)) if "body" in load else 0
    kind = r.text(load, path, "type", ("uniform", "point"))
    out = Load(kind, body)
    if kind == "uniform":
        out.q = r.numbers(load, path, "q", 2)
    else:
        out.node = r.integer(load, path, "node", low=0, high=bodies[body].elements)
        fx, fy = r.numbers(load, path, "force", 2)
        out.point = (fx, fy, r.number(load, path, "moment", 0.0))
    out.time = r.text(load, path, "time", ("constant", "ramp", "sine"), "constant")
    if out.time == "ramp":
        out.ramp_time = r.number(load, path, "ramp_time", positive=True)
    elif out.time == "sine":
        out.frequency = r.number(load, path, "frequency", positive=True)
    return out


def read_case(file: Path, standalone: bool = False) -> StructureCase:
    file = Path(file)
    try:
        with open(file, "rb") as f:
            source = tomllib.load(f)
    except FileNotFoundError:
        raise CaseError(f"{file}: no such case file") from None
    except tomllib.TOMLDecodeError as e:
        raise CaseError(f"{file.name}: {e}") from None
    r = _Reader(file)
    bodies: list[Body] = []
    for i, b in enumerate(source.get("bodies", [])):
        if not b.get("flexible", False):
            continue  # a rigid body belongs to the fluid alone
        body = _body(r, b, f"bodies[{i}]")
        if any(o.name == body.name for o in bodies):
            r.fail(f"bodies[{i}].name", f"= \"{body.name}\": two flexible bodies share this name")
        bodies.append(body)
    if not bodies:
        raise CaseError(f"{file.name}: bodies: no [[bodies]] with flexible = true")
    out = StructureCase(bodies, source=source)
    structure = source.get("structure", {})
    r.only(structure, "structure", STRUCTURE_KEYS)
    if "solver" in structure:
        r.text(structure, "structure", "solver", ("opensees",))
    out.beta = r.number(structure, "structure", "newmark_beta", 0.25, positive=True)
    out.gamma = r.number(structure, "structure", "newmark_gamma", 0.5, positive=True)
    out.tolerance = r.number(structure, "structure", "tolerance", 1e-8, positive=True)
    out.max_iterations = r.integer(structure, "structure", "max_iterations", 30, low=1)
    out.energy_growth_limit = r.number(structure, "structure", "energy_growth_limit", 0.01, positive=True)
    if "gravity" in structure:
        out.gravity = r.numbers(structure, "structure", "gravity", 2)
    if "load" in structure:
        if not isinstance(structure["load"], dict):
            r.fail("structure.load", "expected a table")
        out.load = _load(r, structure["load"], bodies)
    if standalone:
        time = source.get("time")
        if not isinstance(time, dict):
            r.fail("time", "missing (a standalone run needs [time] end and dt)")
        out.end = r.number(time, "time", "end", positive=True)
        out.dt = r.number(time, "time", "dt", positive=True)
    return out
