"""Entry point behind ./mpsfem: `python -m mpsfem_launch run|replay|study|bench ...`."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .bench import BENCHMARKS, run_benchmark
from .replay import replay_structure
from .run import run_case
from .study import DEFAULT_K, coupling_study


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="mpsfem")
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run a case (no case: the built-in demo)")
    run.add_argument("case", nargs="?", type=Path)
    run.add_argument("--output", type=Path, help="output folder (default: [run] output, or runs/<name>)")
    bench = commands.add_parser("bench", help="benchmarks that print figures")
    bench.add_argument("what", choices=sorted(BENCHMARKS))
    bench.add_argument("args", nargs=argparse.REMAINDER)
    replay = commands.add_parser("replay", help="run one solver alone on a run's recorded interface data")
    replay.add_argument("solver", choices=["structure"])
    replay.add_argument("run", type=Path, help="the output folder of a coupled run")
    replay.add_argument("--output", type=Path, help="folder for the replay's output (default: RUN/replay)")
    study = commands.add_parser("study", help="measure a speed-accuracy trade over several runs (resumable)")
    study.add_argument("what", choices=["coupling"])
    study.add_argument("case", nargs="?", type=Path, help="a coupled case (default: the demo)")
    study.add_argument("--k", default=",".join(map(str, DEFAULT_K)), help="substep counts, e.g. 1,5,20")
    study.add_argument("--output", type=Path, help="study folder (default: runs/study-coupling-<case>)")
    args = parser.parse_args(argv)
    if args.command == "run":
        return run_case(args.case, args.output.resolve() if args.output else None)
    if args.command == "study":
        ks = [int(k) for k in args.k.split(",")]
        return coupling_study(args.case, ks, args.output.resolve() if args.output else None)
    if args.command == "replay":
        return replay_structure(args.run.resolve(), args.output.resolve() if args.output else None)
    return run_benchmark(args.what, args.args)


if __name__ == "__main__":
    sys.exit(main())
