"""An analytic fluid participant: the interface points lie on the underside of each
flexible body and feel a prescribed pressure plus a spring term,

    p_j(t) = mean + p0 sin(2 pi f t) + stiffness * (y_ref_j - y_j(t)) - added_mass * a_j(t),

so the coupled problem has a known answer. a_j is the point's vertical acceleration over
the step, (v_j(t) - v_j(t - dt)) / dt from the commanded velocities: the term is the
added mass of the water a plate carries (kg/m^2), the cause of the staggered scheme's
instability for light plates. The last step's velocity is this fake's only state; it
goes back with the window when the coupler repeats one (implicit coupling). Dummy points
(area 0) along the centre line are moved but carry no load.

Case keys: [fluid] solver = "fake-pressure"; [fluid.fake] mean [Pa], p0 [Pa],
frequency [Hz], stiffness [Pa/m], added_mass [kg/m^2], spacing [m].
Fault injection for tests: [fluid.fake] hang_at_step = N (stop answering at step N while
heartbeats go on), malformed_at_step = N (send bytes that are not a message at step N),
finish_delay = S (take S seconds to finish after BYE, heartbeats going on, before answering it),
fail_passes = [[W, P], ...] (cannot take pass P (1 = first) of window W: fails at its second substep, as a fluid
that a trial motion broke, and answers with `failed`).
It keeps no restart state: a resumed run (CONFIG start_ticks > 0) is refused.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import tomllib

import numpy as np

from mpsfem_protocol import Message, Participant, ProtocolError, StepFailed, require, serve


def interface_points(case: dict, spacing: float):
    bodies = [b for b in case.get("bodies", []) if b.get("flexible", False)]
    names, position, normal, area, body = [], [], [], [], []
    for index, b in enumerate(bodies):
        names.append(b["name"])
        start, end, thickness = np.array(b["start"], float), np.array(b["end"], float), float(b["thickness"])
        along = end - start
        length = float(np.linalg.norm(along))
        direction = along / length
        down = np.array([direction[1], -direction[0]])  # the underside's outward normal
        count = max(1, int(round(length / spacing)))
        for i in range(count):
            s = (i + 0.5) / count
            centre = start + s * along
            for offset, n, a in ((0.5 * thickness, down, length / count), (0.0, np.zeros(2), 0.0)):
                position.append(centre + offset * down)
                normal.append(n)
                area.append(a)
                body.append(index)
    return names, np.array(position), np.array(normal), np.array(area), body


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", required=True)
    parser.add_argument("--output")
    parser.add_argument("--endpoint", required=True)
    parser.add_argument("--heartbeat", type=float, default=0.25)
    parser.add_argument("--silence", type=float, default=3.0)
    parser.add_argument("--step-timeout", type=float, default=600.0)
    args = parser.parse_args()

    with open(args.case, "rb") as f:
        case = tomllib.load(f)
    fake = case["fluid"]["fake"]
    known = {"mean", "p0", "frequency", "stiffness", "added_mass", "spacing", "hang_at_step", "malformed_at_step",
             "finish_delay", "fail_passes"}
    for key in fake:
        if key not in known:
            print(f"fluid: {args.case}: fluid.fake.{key}: unknown key (expected one of {', '.join(sorted(known))})", file=sys.stderr)
            return 2
    mean, p0, frequency = float(fake.get("mean", 0.0)), float(fake.get("p0", 0.0)), float(fake.get("frequency", 0.0))
    stiffness, spacing = float(fake.get("stiffness", 0.0)), float(fake.get("spacing", 0.01))
    added_mass = float(fake.get("added_mass", 0.0))
    hang_at, malformed_at = int(fake.get("hang_at_step", -1)), int(fake.get("malformed_at_step", -1))
    finish_delay = float(fake.get("finish_delay", 0.0))
    fail_passes = {(int(w), int(p)) for w, p in fake.get("fail_passes", [])}
    names, position, normal, area, body = interface_points(case, spacing)
    reference_y = position[:, 1].copy()
    hello = {
        "role": "fluid",
        "solver": "fake-pressure",
        "bodies": names,
        "points": {"position": position, "normal": normal, "area": area, "body": body},
    }
    participant = Participant(args.endpoint, "fluid", args.heartbeat, args.silence)
    steps = 0
    dt = 0.0
    last_velocity = np.zeros(len(position))  # vertical, at the end of the last step
    window_start_velocity = last_velocity
    window_pass = 1  # of the current window, counted as the fluid sees them

    def configure(config: Message) -> None:
        nonlocal dt
        dt = float(require(config.data, "dt", kind=float))
        if config.data.get("start_ticks", 0) > 0:
            raise ProtocolError("data.start_ticks", "cannot resume: the fake fluid keeps no restart state")

    def begin_window() -> None:
        nonlocal window_start_velocity, window_pass
        window_start_velocity, window_pass = last_velocity.copy(), 1

    def repeat_window() -> None:
        nonlocal last_velocity, window_pass
        last_velocity, window_pass = window_start_velocity.copy(), window_pass + 1

    def advance(message: Message) -> dict:
        nonlocal steps, last_velocity
        steps += 1
        if steps == hang_at:
            while True:  # alive (heartbeats continue) but never answers
                time.sleep(1.0)
        if steps == malformed_at:
            participant.send_raw(b"\xc1 this is not msgpack")
        if (message.time.window, window_pass) in fail_passes and message.time.substep == 2:
            raise StepFailed(f"fake fluid: told to fail pass {window_pass} of window {message.time.window}")
        y = require(message.data, "position", (len(position), 2))[:, 1]
        t = message.time.seconds
        v = require(message.data, "velocity", (len(position), 2))[:, 1]
        acceleration = (v - last_velocity) / dt
        last_velocity = v.copy()
        pressure = (mean + p0 * math.sin(2.0 * math.pi * frequency * t) + stiffness * (reference_y - y)
                    - added_mass * acceleration)
        pressure[area == 0.0] = 0.0
        return {"pressure": pressure}

    return serve(participant, hello, advance, configure=configure, begin_window=begin_window,
                 repeat_window=repeat_window, finish=lambda: time.sleep(finish_delay))


if __name__ == "__main__":
    sys.exit(main())
