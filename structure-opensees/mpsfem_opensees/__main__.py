"""mpsfem-opensees: coupled (--endpoint), standalone under [structure.load], or a replay of recorded loads (--loads),
with the command line of mpsfem-structure (fem-beam)."""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import h5py
import numpy as np

from mpsfem_protocol import SECONDS_PER_TICK, Message, Participant, ProtocolError, require, serve

from .case import CaseError, StructureCase, read_case
from .model import OpenSeesBeams
from .output import Row, StructureOutput, read_resume_point


def ticks_of(seconds: float) -> int:
    return int(round(seconds / SECONDS_PER_TICK))


class Progress:
    """`@progress time=<s> end=<s> steps=<n>` on stdout, at most twice a second and once at the end."""

    def __init__(self, end_s: float):
        self.end_s, self.last = end_s, time.monotonic()

    def step(self, tick: int, steps: int, force: bool = False) -> None:
        now = time.monotonic()
        if force or now - self.last >= 0.5:
            self.last = now
            print(f"@progress time={tick * SECONDS_PER_TICK:.9g} end={self.end_s:.9g} steps={steps}", flush=True)


class CoupledStructure:
    """The structure's side of a coupled run (protocol/SPEC.md): a window's row is held until the window is
    accepted; a repeated window returns to the state remembered at its start (OpenSeesBeams.restore)."""

    def __init__(self, case: StructureCase, output_file: Path):
        self.solver = OpenSeesBeams(case)
        self.model = self.solver.model
        self.output_file = output_file
        self.output: StructureOutput | None = None
        self.tick = 0
        self.window_start = None
        self.pending: Row | None = None

    def hello(self) -> dict:
        return {"role": "structure", "solver": "opensees", "bodies": [b.name for b in self.model.bodies],
                "nodes": {"position": self.model.positions.astype(float), "body": list(self.model.node_body)},
                "dofs": ["u", "v", "theta"]}

    def state(self) -> dict:
        s = self.solver
        return {"displacement": s.displacement.reshape(-1, 3).copy(), "velocity": s.velocity.reshape(-1, 3).copy(),
                "acceleration": s.acceleration.reshape(-1, 3).copy()}

    def configure(self, config: Message) -> dict:
        dt = require(config.data, "dt", kind=float)
        if not dt > 0:
            raise ProtocolError("data.dt", "must be positive")
        start = config.data.get("start_ticks", 0)
        if not isinstance(start, int) or start < 0:
            raise ProtocolError("data.start_ticks", "must be an integer >= 0")
        no_load = np.zeros(3 * self.model.nodes)
        if start > 0:
            self._resume(float(dt), start)
            return self.state()
        self.solver.start(float(dt), no_load)  # the fluid load at t = 0 is not known yet: at rest, self weight alone
        self.output = StructureOutput(self.output_file, self.model, "coupled")
        self.output.write(Row.of(0, self.solver, no_load, 0))
        self.tick = 0
        return self.state()

    def _resume(self, dt: float, start: int) -> None:
        aside = Path(str(self.output_file) + ".before-resume")
        if self.output_file.exists():
            os.replace(self.output_file, aside)
        if not aside.exists():
            raise ProtocolError("data.start_ticks", f"= {start}: cannot resume: {self.output_file} does not exist")
        try:
            p = read_resume_point(aside, start, self.model.nodes)
        except (RuntimeError, KeyError, OSError) as e:
            raise ProtocolError("data.start_ticks", f"= {start}: cannot resume: {e}") from None
        self.solver.resume(dt, p["displacement"], p["velocity"], p["acceleration"], p["load"], p["energies"],
                           p["initial_energy"])
        self.output = StructureOutput(self.output_file, self.model, "coupled")
        self.output.carry_until(aside, start)
        aside.unlink()
        self.tick = start

    def advance(self, message: Message) -> dict:
        m = self.model.nodes
        force = message.data.get("force")
        if not isinstance(force, np.ndarray) or force.shape != (m, 3):
            raise ProtocolError("data.force", f"expected a float array of shape [{m}, 3]")
        if message.time.tick <= self.tick:
            raise ProtocolError("time.tick", f"= {message.time.tick}: not after the previous step's end {self.tick}")
        if self.pending is not None:
            raise RuntimeError(f"ADVANCE to tick {message.time.tick} before the step to tick {self.pending.tick} "
                               "was accepted or repeated")
        dt = (message.time.tick - self.tick) * SECONDS_PER_TICK
        load = force.reshape(-1).astype(float)
        iterations = self.solver.advance(dt, load)  # data.velocity (the expected velocity) is not needed: no added mass
        self.tick = message.time.tick
        self.pending = Row.of(self.tick, self.solver, load, iterations)
        return self.state()

    def accept_window(self) -> None:
        if self.pending is not None:
            self.output.write(self.pending)
        self.pending = None

    def begin_window(self) -> None:
        self.window_start = (self.solver.checkpoint(), self.tick)

    def repeat_window(self) -> None:
        if self.window_start is None:
            raise RuntimeError("a window repeated before any began")
        checkpoint, self.tick = self.window_start
        self.solver.restore(checkpoint)
        self.pending = None

    def finish(self) -> None:
        if self.output is not None:
            self.output.close()


def analytic_load(solver: OpenSeesBeams, case: StructureCase, t: float) -> np.ndarray:
    load = np.zeros(3 * solver.model.nodes)
    spec = case.load
    if spec is None:
        return load
    if spec.kind == "uniform":
        load = solver.model.uniform_load(spec.body, np.array(spec.q))
    else:
        node = solver.model.first_node[spec.body] + spec.node
        load[3 * node:3 * node + 3] = spec.point
    return spec.factor(t) * load


def run_analytic(case: StructureCase, output_file: Path) -> None:
    solver = OpenSeesBeams(case)
    dt, end = ticks_of(case.dt), ticks_of(case.end)
    solver.start(dt * SECONDS_PER_TICK, analytic_load(solver, case, 0.0))
    output = StructureOutput(output_file, solver.model, "standalone")
    output.write(Row.of(0, solver, analytic_load(solver, case, 0.0), 0))
    progress, steps, reached = Progress(end * SECONDS_PER_TICK), 0, 0
    for tick in range(dt, end + 1, dt):
        load = analytic_load(solver, case, tick * SECONDS_PER_TICK)
        iterations = solver.advance(dt * SECONDS_PER_TICK, load)
        output.write(Row.of(tick, solver, load, iterations))
        reached, steps = tick, steps + 1
        progress.step(reached, steps)
    progress.step(reached, steps, force=True)
    output.close()


def read_recorded_loads(file: Path, nodes: int) -> tuple[np.ndarray, np.ndarray]:
    with h5py.File(file, "r", swmr=True) as f:
        ticks = f["structure/advance/tick"][()].astype(np.int64)
        forces = f["structure/advance/force"][()]
    if forces.shape != (ticks.size, nodes, 3):
        raise RuntimeError(f"{file}: structure/advance/force: expected shape [{ticks.size}, {nodes}, 3] for "
                           f"{ticks.size} steps and this case's {nodes} nodes")
    if ticks.size and np.any(np.diff(np.r_[0, ticks]) <= 0):
        raise RuntimeError(f"{file}: structure/advance/tick: ticks must increase from 0")
    return ticks, forces


def run_recorded(case: StructureCase, loads_file: Path, output_file: Path) -> None:
    solver = OpenSeesBeams(case)
    ticks, forces = read_recorded_loads(loads_file, solver.model.nodes)
    if ticks.size == 0:
        raise RuntimeError(f"{loads_file}: no recorded steps")
    no_load = np.zeros(3 * solver.model.nodes)
    solver.start(int(ticks[0]) * SECONDS_PER_TICK, no_load)
    output = StructureOutput(output_file, solver.model, "replay")
    output.write(Row.of(0, solver, no_load, 0))
    progress, previous = Progress(int(ticks[-1]) * SECONDS_PER_TICK), 0
    for w, tick in enumerate(ticks):
        load = forces[w].reshape(-1)
        iterations = solver.advance((int(tick) - previous) * SECONDS_PER_TICK, load)
        output.write(Row.of(int(tick), solver, load, iterations))
        previous = int(tick)
        progress.step(previous, w + 1)
    progress.step(previous, ticks.size, force=True)
    output.close()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="mpsfem-opensees", description=__doc__.splitlines()[0])
    parser.add_argument("--case", required=True, type=Path, help="case file (TOML)")
    parser.add_argument("--output", required=True, type=Path, help="output folder (gets structure.h5)")
    parser.add_argument("--endpoint", help="coupler endpoint, e.g. tcp://127.0.0.1:5555 (coupled run)")
    parser.add_argument("--heartbeat", type=float, default=0.25, help="heartbeat period [s]")
    parser.add_argument("--silence", type=float, default=3.0, help="coupler silence that counts as lost [s]")
    parser.add_argument("--step-timeout", type=float, default=600.0, help="longest allowed step [s] (not enforced here)")
    parser.add_argument("--loads", type=Path, help="replay recorded nodal loads (coupler HDF5) instead of [structure.load]")
    args = parser.parse_args(argv)  # a resumed coupled run is told by CONFIG start_ticks (protocol/SPEC.md)
    if args.endpoint and args.loads:
        print("mpsfem-opensees: --loads excludes --endpoint", file=sys.stderr)
        return 2
    try:
        standalone = args.endpoint is None
        case = read_case(args.case, standalone=standalone and args.loads is None)
        args.output.mkdir(parents=True, exist_ok=True)
        output_file = args.output / "structure.h5"
        if not standalone:
            coupled = CoupledStructure(case, output_file)
            participant = Participant(args.endpoint, "structure", args.heartbeat, args.silence)
            return serve(participant, coupled.hello(), coupled.advance, configure=coupled.configure,
                         finish=coupled.finish, accept_window=coupled.accept_window,
                         begin_window=coupled.begin_window, repeat_window=coupled.repeat_window)
        if args.loads is None:
            run_analytic(case, output_file)
        else:
            run_recorded(case, args.loads, output_file)
        return 0
    except (CaseError, RuntimeError, OSError, KeyError) as e:
        print(f"mpsfem-opensees: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
