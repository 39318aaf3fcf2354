"""The shortest complete structure participant (protocol/SPEC.md, "Writing a participant"): a rigid body that heaves
on a spring-damper, m v'' + c v' + K v = F_y, integrated exactly over each window for the window's constant load.

Case keys: [structure.sdof] mass [kg/m], stiffness [N/m per m], damping_ratio [-, < 1], nodes [-]; the body is the
first [[bodies]] table with flexible = true (its nodes evenly from start to end). It writes no files, so it cannot
resume and nothing replays or plots it. It passes the structure conformance suite:

    ./mpsfem conformance structure --case protocol/python/mpsfem_conformance/cases/structure_sdof.toml \
        -- python3 protocol/examples/minimal_structure.py
"""

from __future__ import annotations

import argparse
import math
import sys
import tomllib

import numpy as np

from mpsfem_protocol import Message, Participant, ProtocolError, require, serve


def main() -> int:
    # The launcher's command line: --case FILE --output DIR --endpoint URL --heartbeat S --silence S --step-timeout S.
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", required=True)
    parser.add_argument("--endpoint", required=True)
    parser.add_argument("--output")  # the run's shared folder: this solver writes nothing there
    parser.add_argument("--heartbeat", type=float, default=0.25)
    parser.add_argument("--silence", type=float, default=3.0)
    parser.add_argument("--step-timeout", type=float, default=600.0)  # the coupler watches it, not the solver
    args = parser.parse_args()
    with open(args.case, "rb") as f:
        case = tomllib.load(f)
    sdof = case["structure"]["sdof"]
    mass, stiffness, zeta = float(sdof["mass"]), float(sdof["stiffness"]), float(sdof.get("damping_ratio", 0.0))
    count = int(sdof.get("nodes", 11))
    body = next(b for b in case["bodies"] if b.get("flexible", False))
    start, end = np.array(body["start"], float), np.array(body["end"], float)
    nodes = start + np.linspace(0.0, 1.0, count)[:, None] * (end - start)
    now = {"v": 0.0, "dv": 0.0, "ddv": 0.0}  # the heave, its rate and its acceleration
    window_start = dict(now)
    dt = 0.0

    def state() -> dict:
        y, dy, ddy = (np.zeros((count, 3)) for _ in range(3))
        y[:, 1], dy[:, 1], ddy[:, 1] = now["v"], now["dv"], now["ddv"]
        return {"displacement": y, "velocity": dy, "acceleration": ddy}

    def configure(config: Message) -> dict:
        nonlocal dt
        dt = float(require(config.data, "dt", kind=float))
        if config.data.get("start_ticks", 0) > 0:
            raise ProtocolError("data.start_ticks", "cannot resume: this solver keeps no state on disk")
        return state()  # the initial state (at rest: no self weight here)

    def advance(message: Message) -> dict:
        force = float(require(message.data, "force", (count, 3))[:, 1].sum())
        w0 = math.sqrt(stiffness / mass)
        wd = w0 * math.sqrt(1.0 - zeta * zeta)
        x0, dx0 = now["v"] - force / stiffness, now["dv"]  # the offset from the static deflection rings down
        decay, c, s = math.exp(-zeta * w0 * dt), math.cos(wd * dt), math.sin(wd * dt)
        x = decay * (x0 * c + (dx0 + zeta * w0 * x0) / wd * s)
        dx = decay * (dx0 * c - (zeta * w0 * dx0 + w0 * w0 * x0) / wd * s)
        now["v"], now["dv"] = x + force / stiffness, dx
        now["ddv"] = (force - 2.0 * zeta * w0 * mass * dx - stiffness * now["v"]) / mass
        return state()

    hello = {"role": "structure", "solver": "minimal-sdof", "bodies": [body["name"]],
             "nodes": {"position": nodes, "body": [0] * count}, "dofs": ["u", "v", "theta"]}
    participant = Participant(args.endpoint, "structure", args.heartbeat, args.silence)
    return serve(participant, hello, advance, configure=configure,
                 begin_window=lambda: window_start.update(now),  # remember the window's start ...
                 repeat_window=lambda: now.update(window_start))  # ... and go back to it (implicit coupling)


if __name__ == "__main__":
    sys.exit(main())
