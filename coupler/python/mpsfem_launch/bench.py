"""`./mpsfem bench WHAT`: each benchmark is a program that prints its own table."""

from __future__ import annotations

import subprocess
import sys

from mpsfem_analysis import wave_cost

from .scene import BUILD

PROGRAMS = {
    "protocol": [str(BUILD / "protocol" / "bench_round_trip")],
    "fluid": [str(BUILD / "fluid-mps" / "mpsfem-fluid-bench")],
    "structure": [str(BUILD / "structure-fem" / "mpsfem-structure-bench")],
}
# Benchmarks written in Python, over runs of the launcher.
FUNCTIONS = {"waves": wave_cost.main}
BENCHMARKS = sorted(PROGRAMS) + sorted(FUNCTIONS)


def run_benchmark(what: str, args: list[str]) -> int:
    if what in FUNCTIONS:
        return FUNCTIONS[what](args)
    command = PROGRAMS[what] + args
    try:
        return subprocess.call(command)
    except FileNotFoundError:
        print(f"mpsfem: benchmark '{what}' is not built ({command[0]})", file=sys.stderr)
        return 2
