"""What a case asks for: which processes run, with which programs."""

from __future__ import annotations

import os
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(os.environ.get("MPSFEM_ROOT", Path(__file__).resolve().parents[3]))
BUILD = Path(os.environ.get("MPSFEM_BUILD", ROOT / "build"))

# The top-level sections a case may have, and who reads them (cases/FORMAT.md).
SECTIONS = {"run", "time", "coupling", "fluid", "structure", "bodies", "tank", "water", "wavemaker", "sponge", "probes"}

# Programs that speak the protocol, by the name a case gives in `solver`.
FLUID_SOLVERS = {
    "mps": [str(BUILD / "fluid-mps" / "mpsfem-fluid")],
    "fake-pressure": [sys.executable, str(ROOT / "tests" / "fakes" / "fake_fluid.py")],
}
STRUCTURE_SOLVERS = {
    "fem-beam": [str(BUILD / "structure-fem" / "mpsfem-structure")],
    "opensees": [sys.executable, "-m", "mpsfem_opensees"],  # structure-opensees/ (openseespy)
    "fake-sdof": [str(BUILD / "tests" / "fake-structure")],
}
COUPLER = [str(BUILD / "coupler" / "mpsfem-coupler")]


class CaseError(Exception):
    """A case the launcher cannot run; the message names the file and key."""


@dataclass
class Scene:
    case: Path
    name: str
    output: Path
    coupled: bool
    fluid: list[str]
    structure: list[str] = field(default_factory=list)
    # The solvers by the names the case gives them (fem-beam, mps, ...), for reports; None for an external one.
    fluid_solver: str | None = None
    structure_solver: str | None = None


def _solver_command(case_path: Path, section: dict, name: str, known: dict[str, list[str]]) -> list[str]:
    solver = section.get("solver")
    if solver is None:
        raise CaseError(f"{case_path}: {name}.solver: missing (expected one of {', '.join(sorted(known))}, or \"external\")")
    if solver == "external":
        command = section.get("command")
        if not (isinstance(command, list) and command and all(isinstance(c, str) for c in command)):
            raise CaseError(f'{case_path}: {name}.command: solver = "external" needs command = ["program", "arg", ...]')
        if name == "structure":
            _external_structure_keys(case_path, section)
        return [str((case_path.parent / command[0]).resolve()) if command[0].startswith(".") else command[0], *command[1:]]
    if solver not in known:
        raise CaseError(
            f'{case_path}: {name}.solver: = "{solver}": expected one of {", ".join(sorted(known))}, or "external"'
        )
    return known[solver]


def _external_structure_keys(case_path: Path, section: dict) -> None:
    """`[structure] solver = "external"`: no program of this repository reads that section then, so the
    launcher checks it (cases/FORMAT.md): plain keys other than `solver` and `command` are an error (a misspelt
    key would be lost); sub-tables ([structure.sdof], [structure.options], ...) are the program's own options,
    left for it to read and check."""
    for key, value in section.items():
        if key not in ("solver", "command") and not isinstance(value, dict):
            raise CaseError(
                f'{case_path}: structure.{key}: unknown key (with solver = "external", [structure] reads "solver", '
                f'"command" and sub-tables left to the program, e.g. [structure.options])'
            )


def _solver_name(section: dict) -> str | None:
    solver = section["solver"]
    return None if solver == "external" else str(solver)


def read_case_file(case_path: Path) -> dict:
    try:
        with open(case_path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise CaseError(f"{case_path}: no such case file") from None
    except tomllib.TOMLDecodeError as e:
        raise CaseError(f"{case_path}: {e}") from None


def load_scene(case_path: Path, output: Path | None = None) -> Scene:
    case = read_case_file(case_path)
    for section in case:
        if section not in SECTIONS:
            raise CaseError(f"{case_path}: {section}: unknown section (expected one of {', '.join(sorted(SECTIONS))})")
    run = case.get("run", {})
    for key in run:
        if key not in ("name", "output"):
            raise CaseError(f"{case_path}: run.{key}: unknown key (run reads: \"name\", \"output\")")
    name = str(run.get("name", case_path.stem))
    if output is None:
        output = Path(run["output"]) if "output" in run else ROOT / "runs" / name
        if not output.is_absolute():
            output = ROOT / output
    if "fluid" not in case:
        raise CaseError(f"{case_path}: fluid: missing (every scene has a fluid)")
    fluid = _solver_command(case_path, case["fluid"], "fluid", FLUID_SOLVERS)
    # `[structure] solver = "rigid"` holds every body still: the fluid runs alone.
    rigid = case.get("structure", {}).get("solver") == "rigid"
    coupled = not rigid and any(body.get("flexible", False) for body in case.get("bodies", []))
    structure: list[str] = []
    if coupled:
        if "structure" not in case:
            raise CaseError(f"{case_path}: structure: missing (a flexible body needs a structure solver)")
        structure = _solver_command(case_path, case["structure"], "structure", STRUCTURE_SOLVERS)
    return Scene(case_path.resolve(), name, output, coupled, fluid, structure,
                 _solver_name(case["fluid"]), _solver_name(case["structure"]) if coupled else None)
