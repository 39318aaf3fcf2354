"""Helpers for integration tests that run real processes through the launcher."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import h5py

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "cases" / "demo.toml"


def toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    return repr(value)


def write_case(path: Path, case: dict) -> Path:
    """Writes a case dict as TOML (tables and arrays of tables, as case files use)."""
    lines: list[str] = []

    def table(prefix: str, values: dict, array: bool = False) -> None:
        scalars = {k: v for k, v in values.items() if not isinstance(v, dict) and not _is_tables(v)}
        lines.append(f"[[{prefix}]]" if array else f"[{prefix}]")
        lines.extend(f"{k} = {toml_value(v)}" for k, v in scalars.items())
        for k, v in values.items():
            if isinstance(v, dict):
                table(f"{prefix}.{k}", v)
            elif _is_tables(v):
                for item in v:
                    table(f"{prefix}.{k}", item, array=True)

    for name, value in case.items():
        if _is_tables(value):
            for item in value:
                table(name, item, array=True)
        else:
            table(name, value)
    path.write_text("\n".join(lines) + "\n")
    return path


def _is_tables(value) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def demo_case(**sections) -> dict:
    """The demo case with some sections' keys overridden: demo_case(time={"end": 1.0})."""
    with open(DEMO, "rb") as f:
        case = tomllib.load(f)
    for section, overrides in sections.items():
        case.setdefault(section, {})
        for key, value in overrides.items():
            if isinstance(value, dict):
                case[section].setdefault(key, {}).update(value)
            else:
                case[section][key] = value
    return case


def launch(case_file: Path, output: Path, timeout: float = 120.0) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    return subprocess.run(
        [sys.executable, "-m", "mpsfem_launch", "run", str(case_file), "--output", str(output)],
        capture_output=True, text=True, timeout=timeout, env=env,
    )


def start(case_file: Path, output: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "mpsfem_launch", "run", str(case_file), "--output", str(output)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ),
    )


def open_recording(output: Path) -> h5py.File:
    return h5py.File(output / "interface.h5", "r", swmr=True)
