"""The validation suite at a glance (pytest plugin, loaded by tests/conftest.py).

A validation test names what it checks with a marker, and records what it measured before it asserts (a failing
assert ends the test, and the table should still say how far off it was):

    @pytest.mark.benchmark(name="1: hydrostatic plate", figure="mean mid-span deflection", target="within 3%")
    def test_...(measured):
        ...
        measured(f"{mean:.3e} m ({error:+.2%})")

At the end of the run the terminal shows one row per such test (and per validation test without the marker, under
its own name): benchmark, figure, target, measured and result (pass, expected failure with its xfail reason, or
FAIL); `--validation-summary PATH` also writes the table to PATH as Markdown. The C++ validation tests (ctest label
`validation`) report through ctest, before this table. `--list-benchmarks` with `--collect-only` lists the tests with their benchmark and target, running
nothing (`./mpsfem validate --list`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

MEASURED = "measured"  # the user property the `measured` fixture records
MISSING = "-"
NOT_RUN, PASS = "not run", "pass"


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("validation summary")
    group.addoption("--validation-summary", metavar="PATH", type=Path,
                    help="also write the validation table to PATH (Markdown)")
    group.addoption("--list-benchmarks", action="store_true",
                    help="with --collect-only: list the collected benchmark tests with their figure and target")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "benchmark(name, figure, target): what a validation test checks, "
                                       "for the table at the end of ./mpsfem validate")
    config.pluginmanager.register(ValidationSummary(config), "validation-summary")


@pytest.fixture
def measured(record_property):
    """Records the figure a benchmark test measured (text, with its unit), for the validation table."""
    def record(value: str) -> None:
        record_property(MEASURED, value)
    return record


@dataclass
class Row:
    test: str
    benchmark: str
    figure: str
    target: str
    measured: str = MISSING
    result: str = NOT_RUN
    failed: bool = False


class ValidationSummary:
    def __init__(self, config: pytest.Config) -> None:
        self.config = config
        self.rows: dict[str, Row] = {}  # by node id, in collection order

    def pytest_collection_finish(self, session: pytest.Session) -> None:
        for item in session.items:
            # A validation test without its benchmark marker still gets a row, under its own name: no run of the
            # suite leaves a result out of the table.
            marker = item.get_closest_marker("benchmark") or item.get_closest_marker("validation")
            if marker is not None:
                about = {"name": item.name, **marker.kwargs}
                name, figure, target = (str(about.get(key, MISSING)) for key in ("name", "figure", "target"))
                self.rows[item.nodeid] = Row(item.nodeid, name, figure, target)
        if self.config.option.list_benchmarks:
            listing = [[row.test, row.benchmark, row.figure, row.target] for row in self.rows.values()]
            header = ["test", "benchmark", "figure", "target"]
            self.write_table("validation tests", header, listing, [False] * len(listing))

    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        row = self.rows.get(report.nodeid)
        if row is None:
            return
        for name, value in report.user_properties:
            if name == MEASURED:
                row.measured = str(value)
        outcome = result_of(report)
        # Setup, call, teardown: the first phase that does more than pass decides (a failing teardown after a
        # passing call makes the row a failure; an expected failure stays one whatever its teardown does).
        if outcome is not None and row.result in (NOT_RUN, PASS):
            row.result, row.failed = outcome

    def pytest_terminal_summary(self, terminalreporter) -> None:
        if not self.rows or self.config.option.collectonly:
            return
        header = ["benchmark", "figure", "target", "measured", "result"]
        rows = [[row.benchmark, row.figure, row.target, row.measured, row.result] for row in self.rows.values()]
        failed = [row.failed for row in self.rows.values()]
        self.write_table("validation summary", header, rows, failed)
        path = self.config.option.validation_summary
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text("# Validation summary\n\n" + "\n".join(markdown_table(header, rows)) + "\n")
            terminalreporter.write_line(f"validation summary written to {path}")

    def write_table(self, title: str, header: list[str], rows: list[list[str]], failed: list[bool]) -> None:
        reporter = self.config.pluginmanager.get_plugin("terminalreporter")
        reporter.write_sep("=", title)
        lines = markdown_table(header, rows)
        for line in lines[:2]:
            reporter.write_line(line)
        for line, is_failure in zip(lines[2:], failed):
            reporter.write_line(line, red=is_failure, bold=is_failure)


def result_of(report: pytest.TestReport) -> tuple[str, bool] | None:
    """One phase's result for the table and whether it is a failure; None where the phase passed before the call."""
    expected_failure = getattr(report, "wasxfail", None)
    if expected_failure is not None:
        if report.skipped:
            return f"expected failure: {expected_failure}", False
        return f"UNEXPECTED PASS (expected to fail: {expected_failure})", False
    if report.failed:
        return ("FAIL" if report.when == "call" else f"FAIL (error in {report.when})"), True
    if report.skipped:
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        return f"skipped: {reason}", False
    return (PASS, False) if report.when == "call" else None


def markdown_table(header: list[str], rows: list[list[str]]) -> list[str]:
    """A pipe table with padded columns: one text for the terminal and the Markdown file."""
    cells = [[text.replace("|", "\\|").replace("\n", " ") for text in line] for line in [header, *rows]]
    widths = [max(len(line[k]) for line in cells) for k in range(len(header))]

    def line(texts: list[str]) -> str:
        return "| " + " | ".join(text.ljust(width) for text, width in zip(texts, widths)) + " |"

    return [line(cells[0]), line(["-" * width for width in widths]), *(line(texts) for texts in cells[1:])]
