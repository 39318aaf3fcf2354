"""The conformance suite (`./mpsfem conformance`) passes every participant of the repository: each row below is a
program the launcher can start and the conformance case it gets. A new participant is one more row."""

from __future__ import annotations

import subprocess
import sys

import pytest

from mpsfem_conformance import DEFAULT_CASES
from mpsfem_launch.scene import FLUID_SOLVERS, ROOT, STRUCTURE_SOLVERS

CASES = DEFAULT_CASES["structure"].parent
MINIMAL = [sys.executable, str(ROOT / "protocol" / "examples" / "minimal_structure.py")]

PARTICIPANTS = {  # name: (role, command, case)
    "fem-beam": ("structure", STRUCTURE_SOLVERS["fem-beam"], "structure_beam.toml"),
    "opensees": ("structure", STRUCTURE_SOLVERS.get("opensees"), "structure_beam.toml"),
    "fake-sdof": ("structure", STRUCTURE_SOLVERS["fake-sdof"], "structure_sdof.toml"),
    "minimal-structure": ("structure", MINIMAL, "structure_sdof.toml"),
    "mps": ("fluid", FLUID_SOLVERS["mps"], "fluid_mps.toml"),
    "fake-pressure": ("fluid", FLUID_SOLVERS["fake-pressure"], "fluid_fake.toml"),
}


def conformance(role: str, command: list[str], case: str, *options: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "mpsfem_conformance", role, "--case", str(CASES / case), *options,
                           "--", *command], capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("name", sorted(PARTICIPANTS))
def test_the_participant_passes_every_check(name):
    role, command, case = PARTICIPANTS[name]
    if command is None:
        pytest.skip(f"{name}: not registered in mpsfem_launch.scene")
    if name == "opensees":
        pytest.importorskip("openseespy")
    result = conformance(role, command, case)
    print(result.stdout, result.stderr)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "FAIL" not in result.stdout
    checks = [line.split(":")[0] for line in result.stdout.splitlines() if line.startswith("PASS")]
    for check in ("PASS handshake", "PASS repeated window", "PASS heartbeats", "PASS shutdown", "PASS wrong version",
                  "PASS missing data field", "PASS oversized array", "PASS silent coupler"):
        assert check in checks
    assert ("PASS known answer" if role == "structure" else "PASS prescribed motion") in checks


def test_a_failed_check_is_named_and_fails_the_suite():
    # fake-sdof does repeat windows: declared staggered-only, it does not refuse the repeat the suite then sends.
    result = conformance("structure", STRUCTURE_SOLVERS["fake-sdof"], "structure_sdof.toml", "--no-repeat")
    assert result.returncode == 1, result.stdout + result.stderr
    assert "FAIL repeat refused: answered RESULT" in result.stdout
    assert "failed: repeat refused" in result.stdout


def test_a_participant_that_never_says_hello_fails_the_handshake(tmp_path):
    silent = tmp_path / "silent.py"
    silent.write_text("import time\ntime.sleep(30)\n")
    result = conformance("structure", [sys.executable, str(silent)], "structure_sdof.toml", "--startup", "1")
    assert result.returncode == 1
    assert result.stdout.splitlines()[1].startswith("FAIL handshake: no HELLO within 1 s")
