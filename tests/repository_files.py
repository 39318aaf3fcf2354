"""The files of this git checkout, for the tests that check the repository itself."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def repository_files(*, untracked: bool = False) -> list[Path]:
    """The files git tracks (with `untracked`, also the new ones it does not ignore), as they are in the working tree;
    the test skips where the tree is not a git checkout (an unpacked archive, say)."""
    try:
        top = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--show-toplevel"], capture_output=True,
                             text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip(f"{ROOT} is not a git checkout")
    if Path(top).resolve() != ROOT:
        pytest.skip(f"{ROOT} is not a git checkout of its own (it lies in {top})")
    command = ["git", "-C", str(ROOT), "ls-files", "-z", "--cached"]
    if untracked:
        command += ["--others", "--exclude-standard"]
    listed = subprocess.run(command, capture_output=True, check=True).stdout.decode().split("\0")
    # A file removed from the working tree but not yet from the index is not part of the tree any more.
    return sorted({ROOT / name for name in listed if name and (ROOT / name).is_file()})
