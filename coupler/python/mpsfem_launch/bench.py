"""`./mpsfem bench WHAT`: each benchmark is a program that prints its own table."""

from __future__ import annotations

import subprocess
import sys

from .scene import BUILD

BENCHMARKS = {
    "protocol": [str(BUILD / "protocol" / "bench_round_trip")],
    "fluid": [str(BUILD / "fluid-mps" / "mpsfem-fluid-bench")],
    "structure": [str(BUILD / "structure-fem" / "mpsfem-structure-bench")],
}


def run_benchmark(what: str, args: list[str]) -> int:
    command = BENCHMARKS[what] + args
    try:
        return subprocess.call(command)
    except FileNotFoundError:
        print(f"mpsfem: benchmark '{what}' is not built ({command[0]})", file=sys.stderr)
        return 2
