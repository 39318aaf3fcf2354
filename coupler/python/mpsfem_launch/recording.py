"""A coupled run's recording (RUN/interface.h5, protocol/SPEC.md "Recording") as the replays read it, and how a
replayed field is compared with the recorded one.

Both replays (`replay_structure`, `replay_fluid`) open a run with `open_run`, which checks that the folder holds a
case and a recording, and compare with `compare`, which finds the largest difference of a field and the first
window where the two differ."""

from __future__ import annotations

import math
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from .scene import CaseError, Scene, load_scene


class RecordingError(Exception):
    """RUN cannot be replayed: it is not a coupled run's folder, or its recording lacks what the replay needs."""


@dataclass
class Run:
    folder: Path
    case: Path
    recording: Path
    scene: Scene  # the case's processes, with the replay's output folder

    def open(self) -> h5py.File:
        return h5py.File(self.recording, "r", swmr=True)


def open_run(run: Path, output: Path) -> Run:
    case, recording = run / "case.toml", run / "interface.h5"
    if not recording.exists():
        raise RecordingError(f"{recording}: no recorded interface data (is {run} the output folder of a coupled run?)")
    if not case.exists():
        raise RecordingError(f"{case}: missing (a coupled run's folder holds the case it ran)")
    try:
        scene = load_scene(case, output)
    except CaseError as e:
        raise RecordingError(str(e)) from None
    if not scene.coupled:
        raise RecordingError(f"{case}: not a coupled case (no flexible body): nothing to replay")
    return Run(run, case, recording, scene)


def case_coupling(case: Path) -> dict:
    with open(case, "rb") as f:
        return tomllib.load(f).get("coupling", {})


@dataclass
class Comparison:
    """One field of the replay against the recording, row for row. `rows` name each row for the report (e.g.
    "window 3, pass 2, substep 1"); `windows` give each row's window. Differences are absolute; `scale` is the
    largest recorded magnitude, which a relative tolerance multiplies."""

    field: str
    unit: str
    largest: float  # the largest absolute difference (inf where one side has a value and the other none)
    scale: float
    first_row: int | None  # the first row that differs at all (None: bit for bit)
    first_above_row: int | None  # the first row whose difference is above the tolerance

    @property
    def same_bits(self) -> bool:
        return self.first_row is None

    @property
    def relative(self) -> float:
        return self.largest / self.scale if self.scale > 0 else (0.0 if self.largest == 0 else math.inf)


def compare(field: str, unit: str, recorded: np.ndarray, replayed: np.ndarray, tolerance: float) -> Comparison:
    """Row 0 of both arrays is the first row compared. NaN rows (a pass the fluid could not take) must be NaN on
    both sides; a value against a NaN counts as an infinite difference."""
    assert recorded.shape == replayed.shape, (recorded.shape, replayed.shape)
    rows = recorded.shape[0]
    a = recorded.reshape(rows, -1)
    b = replayed.reshape(rows, -1)
    both_nan = np.isnan(a) & np.isnan(b)
    one_nan = np.isnan(a) ^ np.isnan(b)
    difference = np.where(both_nan, 0.0, np.abs(a - b))
    difference[one_nan] = np.inf
    # Bit for bit: the same float64 bits, except that NaN equals NaN (+0 and -0 count as a difference of 0).
    bits_differ = ~(both_nan | (a.view(np.int64) == b.view(np.int64))) if rows else np.zeros((0, 0), bool)
    finite = np.abs(a[np.isfinite(a)])
    scale = float(finite.max()) if finite.size else 0.0
    per_row = difference.max(axis=1) if difference.size else np.zeros(rows)
    differing = np.flatnonzero(bits_differ.any(axis=1)) if rows else np.array([], int)
    above = np.flatnonzero(per_row > tolerance * scale)
    return Comparison(field, unit, float(per_row.max()) if rows else 0.0, scale,
                      int(differing[0]) if differing.size else None, int(above[0]) if above.size else None)


def describe(c: Comparison, where: list[str], tolerance: float) -> str:
    """One line per field: `pressure: bit for bit` or its largest difference and where it starts."""
    if c.same_bits:
        return f"  {c.field}: bit for bit"
    line = (f"  {c.field}: largest difference {c.largest:.3e} {c.unit} ({c.relative:.2e} of the largest recorded "
            f"{c.scale:.3e} {c.unit}); first differs in {where[c.first_row]}")
    if tolerance > 0 and c.first_above_row is not None:
        line += f"; first above the tolerance in {where[c.first_above_row]}"
    return line


def verdict(comparisons: list[Comparison], tolerance: float) -> str:
    if all(c.same_bits for c in comparisons):
        return "same (bit for bit)"
    if all(c.first_above_row is None for c in comparisons):
        return f"same to within the tolerance {tolerance:g}"
    return "DIFFERENT" + (" (tolerance 0: bit for bit)" if tolerance == 0 else f" (above the tolerance {tolerance:g})")


def say(text: str) -> None:
    print(f"mpsfem: {text}", file=sys.stderr, flush=True)
