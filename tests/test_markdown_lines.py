"""Markdown prose stays readable in a terminal and in a diff: no line over 120 characters in README.md and every
other Markdown file of the repository, outside fenced code blocks and table rows, and except a line that is only a
link (a URL cannot be wrapped). docs/notes/ holds dated lab notes, kept as they were written."""

from __future__ import annotations

import re
from pathlib import Path

from repository_files import ROOT, repository_files

LONGEST_LINE = 120
EXEMPT_FOLDERS = [Path("docs/notes")]
FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
# An optional list or quote marker, then one link alone: <url>, a bare URL, [text](url) or a reference definition.
LINK_ONLY = re.compile(r"^\s*(?:[-*+]\s+|\d+[.)]\s+|>\s*)?"
                       r"(?:<\S+>|\S*https?://\S+|\[[^\]]*\]\([^)\s]*\)|\[[^\]]+\]:\s*\S+(?:\s+\"[^\"]*\")?)\s*$")


def long_prose_lines(text: str) -> list[tuple[int, int]]:
    """(line number, length) of each prose line over the limit."""
    found, fence = [], None
    for number, line in enumerate(text.splitlines(), start=1):
        opening = FENCE.match(line)
        if fence is None and opening:
            fence = opening.group(1)
        elif fence is not None:
            if line.strip().startswith(fence[0] * len(fence)) and not line.strip().strip(fence[0]):
                fence = None
        elif len(line) > LONGEST_LINE and not line.lstrip().startswith("|") and not LINK_ONLY.match(line):
            found.append((number, len(line)))
    return found


def markdown_files() -> list[Path]:
    return [path for path in repository_files(untracked=True)
            if path.suffix == ".md" and not any(path.relative_to(ROOT).is_relative_to(f) for f in EXEMPT_FOLDERS)]


def test_the_long_prose_lines_finder_skips_code_tables_and_links():
    long = "word " * 30
    text = "\n".join([long, "```", long, "```", "| " + long, "[a link](https://example.org/" + "x" * 130 + ")",
                      "~~~~", long, "~~~", long, "~~~~", long])
    assert long_prose_lines(text) == [(1, len(long)), (12, len(long))]


def test_no_markdown_prose_line_is_over_120_characters():
    offending = [f"{path.relative_to(ROOT)}:{number}: {length} characters"
                 for path in markdown_files() for number, length in long_prose_lines(path.read_text())]
    assert not offending, f"{len(offending)} prose lines over {LONGEST_LINE} characters:\n" + "\n".join(offending)
