"""The validation table (tests/validation_summary.py) on a small synthetic suite, run by a pytest of its own: a
pass, an expected failure with its reason and a new failure each get their row (and a validation test without its
benchmark marker one under its own name), and --list-benchmarks lists the tests without running them."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

SYNTHETIC_SUITE = '''
import pytest

@pytest.mark.benchmark(name="synthetic 1", figure="mean deflection", target="within 3%")
def test_within_its_target(measured):
    measured("+0.4%")

@pytest.mark.benchmark(name="synthetic 2", figure="tip peak", target="39-50 mm")
@pytest.mark.xfail(reason="peaks at 35.7 mm", strict=False)
def test_known_to_fall_short(measured):
    measured("35.7 mm")
    assert False

@pytest.mark.benchmark(name="synthetic 3", figure="surge front", target="within 5%")
def test_newly_broken(measured):
    measured("+18%")
    assert False

@pytest.mark.validation
def test_without_its_marker():
    pass

def test_outside_the_validation_suite():
    pass
'''


def run_pytest(folder: Path, *options: str) -> subprocess.CompletedProcess:
    (folder / "test_synthetic.py").write_text(SYNTHETIC_SUITE)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]))
    return subprocess.run([sys.executable, "-m", "pytest", "-p", "validation_summary", "-p", "no:cacheprovider",
                           "test_synthetic.py", *options], cwd=folder, env=env, capture_output=True, text=True,
                          timeout=120)


def table_rows(text: str) -> list[list[str]]:
    """The cells of a pipe table's rows, without its header and rule."""
    lines = [line for line in text.splitlines() if line.startswith("|")]
    return [[cell.strip() for cell in line.strip("|").split("|")] for line in lines[2:]]


def test_the_table_shows_a_pass_an_expected_failure_with_its_reason_and_a_failure(tmp_path):
    summary = tmp_path / "out" / "validation-summary.md"
    result = run_pytest(tmp_path, "--validation-summary", str(summary))
    assert result.returncode == 1, result.stdout + result.stderr
    expected = [
        ["synthetic 1", "mean deflection", "within 3%", "+0.4%", "pass"],
        ["synthetic 2", "tip peak", "39-50 mm", "35.7 mm", "expected failure: peaks at 35.7 mm"],
        ["synthetic 3", "surge front", "within 5%", "+18%", "FAIL"],
        ["test_without_its_marker", "-", "-", "-", "pass"],
    ]
    assert table_rows(summary.read_text()) == expected
    terminal = result.stdout[result.stdout.index("validation summary"):]
    assert table_rows(terminal) == expected, result.stdout


def test_the_listing_names_each_benchmark_test_without_running_it(tmp_path):
    result = run_pytest(tmp_path, "--collect-only", "-q", "--list-benchmarks")
    assert result.returncode == 0, result.stdout + result.stderr
    listing = result.stdout[result.stdout.index("validation tests"):]
    assert table_rows(listing) == [
        ["test_synthetic.py::test_within_its_target", "synthetic 1", "mean deflection", "within 3%"],
        ["test_synthetic.py::test_known_to_fall_short", "synthetic 2", "tip peak", "39-50 mm"],
        ["test_synthetic.py::test_newly_broken", "synthetic 3", "surge front", "within 5%"],
        ["test_synthetic.py::test_without_its_marker", "test_without_its_marker", "-", "-"],
    ]
    assert "validation summary" not in result.stdout
