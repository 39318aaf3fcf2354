"""`./mpsfem pack SOURCE DEST`: a copy of a run, or of every run in a study folder, that holds only what its tables,
its figures and its resumption need, with its HDF5 files deflated: small enough to keep in the repository, so that
a run longer than a session goes on on the next machine (`./mpsfem pack DEST runs/NAME`, then the run's or the
study's own command, with --resume for a run).

Kept: every case.toml, done.json and timing.json; fluid.h5, structure.h5 and interface.h5 (shuffled and deflated,
bit for bit the same values), interface.h5's per-substep fluid rows only for the pass each window accepted (an
implicitly coupled run records every pass; the accepted ones are all that its figures of merit read), less the
points' positions and velocities (fluid/advance/position and velocity: derivable from the structure's states; the
fluid-side energy of `study coupling` reads the velocities, so it is computed on a run's own record, not on a
pack). Of the particle snapshots only a run's restart point, and only where the run has not reached its case's end:
the latest complete snapshot (fluid only) or the one at the latest window end where the fluid, the structure and
the coupler all saved their state (coupled; mpsfem_launch/restart_point.py). Also kept: a folder's states/ (the particle states
`bench waves` starts from, STATES, so that the benchmark runs again on the next machine) and a study's
wave_cost.json. Left out: logs, every other snapshot, the XDMF index (the fluid writes it again when it resumes),
pids.json and fluid.h5.before-resume.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tomllib
from pathlib import Path

import h5py
import numpy as np

from mpsfem_launch.restart_point import common_restart_tick, complete_snapshots

from .coupling_metrics import accepted_substeps

RECORDS = ("fluid.h5", "structure.h5", "interface.h5")
SMALL_FILES = ("case.toml", "done.json", "timing.json", "wave_cost.json")
STATES = "states"  # kept snapshots, each at STATES/<name>/snapshots/step_N.h5 (wave_cost.py)
# The points' kinematics: the structure's states through the mapping give them again.
DERIVABLE = ("fluid/advance/position", "fluid/advance/velocity")


class PackError(Exception):
    pass


def _live_pid(run: Path) -> int | None:
    """A process of the run that is still alive (in pids.json, and with the run's folder on its command line)."""
    try:
        pids = json.loads((run / "pids.json").read_text())
    except (OSError, ValueError):
        return None
    for pid in pids.values():
        try:
            command_line = Path(f"/proc/{int(pid)}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except (OSError, ValueError):
            continue
        if str(run.resolve()) in command_line:
            return int(pid)
    return None


def _reached_end(run: Path) -> bool:
    """Whether the run's fluid record reaches its case's [time] end (within half a step)."""
    with open(run / "case.toml", "rb") as f:
        time = tomllib.load(f)["time"]
    try:
        with h5py.File(run / "fluid.h5", "r", swmr=True) as f:
            last = float(f["steps"][-1, 0]) if f["steps"].shape[0] else -1.0
    except (OSError, KeyError):
        return False
    return last >= float(time["end"]) - 0.5 * float(time["dt"])


def restart_snapshot(run: Path) -> Path | None:
    """The snapshot a resumed run would start from: for a coupled run (interface.h5 present) the one at the latest
    common window end, else the latest complete one; None when there is none."""
    snapshots = complete_snapshots(run)
    if not snapshots:
        return None
    if (run / "interface.h5").exists():
        return snapshots.get(common_restart_tick(run / "case.toml", run))
    return snapshots[max(snapshots)]


def _clear_writer_flag(file: Path) -> None:
    # A writer that was killed leaves the SWMR flag set, and h5repack or h5py's "r+" would refuse the file.
    subprocess.run(["h5clear", "-s", str(file)], capture_output=True)


def _deflate(source: Path, dest: Path, root: Path, folder: Path | None = None) -> None:
    """h5repack source into dest; folder: where the file's relative paths start (source's own folder unless given)."""
    _clear_writer_flag(source)
    done = subprocess.run(["h5repack", "-f", "SHUF", "-f", "GZIP=4", str(source), str(dest)], capture_output=True, text=True)
    if done.returncode != 0:
        raise PackError(f"pack: h5repack {source}: {done.stderr.strip() or done.stdout.strip()}")
    _relative_paths(dest, (folder or source.parent).resolve(), root)


def _keep_rows(dataset: h5py.Dataset, keep: np.ndarray) -> None:
    rows = dataset[()][keep]
    dataset.resize(len(rows), axis=0)
    dataset[...] = rows


def _keep_accepted_passes(file: Path) -> str | None:
    """Drops the fluid/advance and fluid/result rows of passes a window did not accept. Says what it did, or None
    when the record holds no per-substep fluid rows."""
    with h5py.File(file, "r+") as f:
        if "fluid/advance/iter" not in f:
            return None
        advance_tick, result_tick = f["fluid/advance/tick"][()], f["fluid/result/tick"][()]
        # Row for row (protocol/SPEC.md); a run that failed has one ADVANCE more than RESULTs.
        if not np.array_equal(result_tick, advance_tick[: len(result_tick)]):
            return f"{file.name}: fluid/result is not row for row with fluid/advance (recorded before that rule): kept whole"
        accepted = accepted_substeps(f, f["windows/tick"].shape[0])
        for dataset in f["fluid/advance"].values():
            _keep_rows(dataset, accepted)
        for dataset in f["fluid/result"].values():
            _keep_rows(dataset, accepted[: len(result_tick)])
        # Three quarters of the packed record, and derivable. A run resumed from the pack carries NaN rows in
        # their place (protocol/SPEC.md, Recording).
        for name in DERIVABLE:
            if name in f:
                del f[name]
        return (f"{file.name}: fluid rows of the accepted passes kept, {int(accepted.sum())} of {len(accepted)}; "
                f"{' and '.join(DERIVABLE)} left out")


def _relative_paths(file: Path, folder: Path, root: Path) -> None:
    """No path of the machine a run ran on stays in its kept copy (fluid.h5 names its case file by its absolute
    path): a path within the packed folder (root) becomes relative to the file's folder, any other its file name."""
    with h5py.File(file, "r+") as f:
        for key, value in f.attrs.items():
            text = value.decode(errors="replace") if isinstance(value, bytes) else value
            if isinstance(text, str) and text.startswith("/"):
                path = Path(text)
                f.attrs[key] = os.path.relpath(path, folder) if path.is_relative_to(root) else path.name


def _pack_folder(source: Path, dest: Path, root: Path) -> list[str]:
    """Copies one folder's small files and records; returns what it did, one line each."""
    dest.mkdir(parents=True, exist_ok=True)
    lines = []
    for name in SMALL_FILES:
        if (source / name).exists():
            shutil.copyfile(source / name, dest / name)
    for name in RECORDS:
        if not (source / name).exists():
            continue
        record = source / name
        if name == "interface.h5":  # thinned on a copy: the run's own record stays whole
            record = dest / (name + ".thinning")
            shutil.copyfile(source / name, record)
            _clear_writer_flag(record)
            lines += [line for line in [_keep_accepted_passes(record)] if line]
        _deflate(record, dest / name, root, folder=source)
        if record != source / name:
            record.unlink()
        lines.append(f"{dest / name}: {(source / name).stat().st_size / 1e6:.1f} -> {(dest / name).stat().st_size / 1e6:.1f} MB")
    if (source / "fluid.h5").exists() and (source / "case.toml").exists() and not _reached_end(source):
        snapshot = restart_snapshot(source)
        if snapshot is None:
            lines.append(f"{source}: not at its end and no restart point: only its records are kept")
        else:
            (dest / "snapshots").mkdir(exist_ok=True)
            _deflate(snapshot, dest / "snapshots" / snapshot.name, root)
            with h5py.File(snapshot, "r") as f:
                t = float(f.attrs["time"])
            lines.append(f"{dest / 'snapshots' / snapshot.name}: restart point at t = {t:.6g} s")
    for state in sorted((source / STATES).glob("*/snapshots/step_*.h5")):
        kept = dest / state.relative_to(source)
        kept.parent.mkdir(parents=True, exist_ok=True)
        _deflate(state, kept, root)
        lines.append(f"{kept}: kept state")
    return lines


def pack(source: Path, dest: Path) -> int:
    if not source.is_dir():
        raise PackError(f"pack: {source}: no such folder")
    if source.resolve() == dest.resolve():
        raise PackError("pack: SOURCE and DEST are the same folder")
    if shutil.which("h5repack") is None:
        raise PackError("pack: h5repack not found (Debian package hdf5-tools)")
    folders = sorted({p.parent for name in (*SMALL_FILES, *RECORDS, STATES) for p in source.rglob(name)})
    for folder in folders:
        pid = _live_pid(folder)
        if pid is not None:
            raise PackError(f"pack: {folder} is still running (process {pid}): stop it first (it resumes where it stopped)")
    for folder in folders:
        for line in _pack_folder(folder, dest / folder.relative_to(source), source.resolve()):
            print(line)
    print(f"pack: {len(folders)} folders from {source} in {dest}")
    return 0

