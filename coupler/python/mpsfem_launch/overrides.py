"""`./mpsfem run CASE --set fluid.spacing=0.015`: a variant of a case without a copy of it in cases/.

The variant is written to the run's output folder as case.toml (where every run keeps the case it ran), so the
run stays reproducible from its own folder and `--resume` with the same settings continues it."""

from __future__ import annotations

import tomllib
from pathlib import Path

import tomli_w

from .scene import read_case_file


class OverrideError(ValueError):
    """An override that cannot be applied; the message names it."""


def _value(text: str):
    # A TOML value (0.015, true, "cg-ic", [1, 2]); anything that is not one is taken as a bare string.
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_override(case: dict, override: str) -> None:
    """Sets one `section.key=value` (array entries by index: `bodies.0.flexible=true`) in case, in place."""
    path, sep, text = override.partition("=")
    keys = path.strip().split(".")
    if not sep or len(keys) < 2 or not all(keys):
        raise OverrideError(f"--set {override}: expected section.key=value, e.g. fluid.spacing=0.015")
    node = case
    for depth, key in enumerate(keys[:-1]):
        where = ".".join(keys[: depth + 1])
        if isinstance(node, list):
            if not key.isdigit() or int(key) >= len(node):
                raise OverrideError(f"--set {override}: {where}: the case has {len(node)} entries there (index from 0)")
            node = node[int(key)]
        else:
            node = node.setdefault(key, {})
        if not isinstance(node, (dict, list)):
            raise OverrideError(f"--set {override}: {where}: is a value, not a table")
    if isinstance(node, list):
        raise OverrideError(f"--set {override}: {path}: ends at an array; name an entry's key")
    node[keys[-1]] = _value(text.strip())


def write_variant(case_path: Path, overrides: list[str], destination: Path) -> Path:
    """Writes case_path with overrides applied to destination and returns it. Relative programs
    (`command = ["./x"]`) are made absolute first, since the variant lives in another folder."""
    case = read_case_file(case_path)
    for override in overrides:
        apply_override(case, override)
    for section in case.values():
        command = section.get("command") if isinstance(section, dict) else None
        if isinstance(command, list) and command and isinstance(command[0], str) and command[0].startswith("."):
            command[0] = str((case_path.parent / command[0]).resolve())
    destination.parent.mkdir(parents=True, exist_ok=True)
    destination.write_bytes(tomli_w.dumps(case).encode())
    return destination
