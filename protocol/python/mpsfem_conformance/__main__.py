"""`python -m mpsfem_conformance structure|fluid [options] -- CMD ...` (./mpsfem conformance): each check's name,
PASS or FAIL and why; exit 1 when any fails, 2 when the suite cannot start."""

from __future__ import annotations

import argparse
import shlex
import sys
import tempfile
from pathlib import Path

from .suite import DEFAULT_CASES, Suite


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    command = argv[argv.index("--") + 1:] if "--" in argv else []
    own = argv[:argv.index("--")] if "--" in argv else argv
    parser = argparse.ArgumentParser(
        prog="mpsfem conformance",
        description="Drive a participant through the protocol alone (the suite plays the coupler) and report each "
                    "check. CMD is started as CMD --case FILE --output DIR --endpoint URL --heartbeat S --silence S "
                    "--step-timeout S.",
        epilog="e.g. ./mpsfem conformance structure -- build/structure-fem/mpsfem-structure")
    parser.add_argument("role", choices=["structure", "fluid"])
    parser.add_argument("--case", type=Path, help="the case handed to the participant (default: "
                        + ", ".join(f"{r}: {p.name}" for r, p in DEFAULT_CASES.items()) + f", in {DEFAULT_CASES['fluid'].parent})")
    parser.add_argument("--no-repeat", action="store_true",
                        help="the participant cannot repeat a window (staggered coupling only): check that it refuses")
    parser.add_argument("--work", type=Path, help="keep each session's output folder and log here (default: a "
                        "temporary folder, removed)")
    parser.add_argument("--startup", type=float, default=60.0, help="seconds to wait for HELLO (default 60)")
    parser.add_argument("--step", type=float, default=60.0, help="seconds to wait for one answer (default 60)")
    args = parser.parse_args(own)
    if not command:
        parser.error("no participant: give its command after --, e.g. -- python3 my_structure.py")
    case = args.case or DEFAULT_CASES[args.role]

    def run(work: Path) -> int:
        suite = Suite(args.role, command, case, work, repeat=not args.no_repeat, startup=args.startup, step=args.step)
        suite.report = lambda o: print(f"{'PASS' if o.passed else 'FAIL'} {o.name}: {o.reason}", flush=True)
        print(f"conformance {args.role}: {shlex.join(command)} with {case}", flush=True)
        outcomes = suite.run()
        failed = [o.name for o in outcomes if not o.passed]
        print(f"{len(outcomes) - len(failed)} of {len(outcomes)} checks passed"
              + (f"; failed: {', '.join(failed)}" if failed else ""), flush=True)
        if failed and args.work is None:
            print("(rerun with --work DIR to keep the participant's logs)", flush=True)
        return 1 if failed else 0

    try:
        if args.work:
            args.work.mkdir(parents=True, exist_ok=True)
            return run(args.work.resolve())
        with tempfile.TemporaryDirectory(prefix="mpsfem-conformance-") as work:
            return run(Path(work))
    except (OSError, KeyError, ValueError) as e:
        print(f"mpsfem conformance: cannot run the suite: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
