"""The checks: one normal session (handshake, steps, a repeated window, heartbeats, shutdown) and one session
for each fault (a malformed message, an ABORT, a silent coupler), each check with its outcome and reason."""

from __future__ import annotations

import math
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import msgpack
import numpy as np

from mpsfem_protocol import SECONDS_PER_TICK, Message, Time, encode

from .driver import Session, SessionError
from .models import HeaveMotion, structure_model

CASES = Path(__file__).resolve().parent / "cases"
DEFAULT_CASES = {"structure": CASES / "structure_beam.toml", "fluid": CASES / "fluid_mps.toml"}


@dataclass
class Outcome:
    name: str
    passed: bool
    reason: str


class Suite:
    def __init__(self, role: str, command: list[str], case: Path, work: Path, repeat: bool = True,
                 heartbeat: float = 0.1, startup: float = 60.0, step: float = 60.0):
        self.role, self.command, self.case_path, self.work = role, command, case.resolve(), work
        self.repeat, self.heartbeat, self.startup, self.step = repeat, heartbeat, startup, step
        with open(self.case_path, "rb") as f:
            self.case = tomllib.load(f)
        self.dt_f = float(self.case["time"]["dt"])
        self.k = int(self.case.get("coupling", {}).get("substeps", 1))
        self.dt_f_ticks = round(self.dt_f / SECONDS_PER_TICK)
        self.window_ticks = self.k * self.dt_f_ticks
        self.windows = max(3, round(float(self.case["time"]["end"]) / (self.window_ticks * SECONDS_PER_TICK)))
        self.end_ticks = self.windows * self.window_ticks
        self.outcomes: list[Outcome] = []
        self.report: Callable[[Outcome], None] = lambda outcome: None

    # --- helpers -------------------------------------------------------------------------------------------------
    def record(self, name: str, passed: bool, reason: str) -> None:
        outcome = Outcome(name, passed, reason)
        self.outcomes.append(outcome)
        self.report(outcome)

    def session(self, name: str, silence: float = 3.0) -> Session:
        return Session(self.command, self.role, self.case_path, self.work / name, self.heartbeat, silence, self.step)

    def config_data(self, drop: str = "") -> dict:
        structure = self.role == "structure"
        ticks = self.window_ticks if structure else self.dt_f_ticks
        data = {"dt": ticks * SECONDS_PER_TICK, "dt_ticks": ticks, "substeps": self.k, "end_ticks": self.end_ticks}
        data.pop(drop, None)
        return data

    def window_times(self, n: int, iteration: int = 0) -> list[Time]:
        if self.role == "structure":
            return [Time(window=n, substep=0, iter=iteration, tick=n * self.window_ticks)]
        return [Time(window=n, substep=i, iter=iteration, tick=((n - 1) * self.k + i) * self.dt_f_ticks)
                for i in range(1, self.k + 1)]

    def interface_size(self, hello: Message) -> int:
        key = "nodes" if self.role == "structure" else "points"
        return len(hello.data[key]["position"])

    def configure(self, s: Session) -> None:
        s.send("CONFIG", Time(), self.config_data())
        if self.role == "structure":
            s.expect("RESULT", self.step, Time())

    def advance_data(self, hello: Message, t: Time, scale: float = 1.0, rows: int | None = None) -> dict:
        if self.role == "structure":
            nodes, body = hello.data["nodes"]["position"], hello.data["nodes"]["body"]
            force = scale * self.model.force(t.seconds, nodes, body) if rows is None else np.zeros((rows, 3))
            return {"force": force, "velocity": np.zeros_like(force)}
        reference = hello.data["points"]["position"] if rows is None else np.zeros((rows, 2))
        position, velocity = HeaveMotion().at(t.seconds, reference, scale)
        return {"position": position, "velocity": velocity}

    # --- the normal session --------------------------------------------------------------------------------------
    def run(self) -> list[Outcome]:
        self.model = structure_model(self.case, self.windows * self.window_ticks * SECONDS_PER_TICK) \
            if self.role == "structure" else None
        self.normal_session()
        if self.outcomes[0].passed:  # without a HELLO every other session would fail the same way
            self.fault_sessions()
        return self.outcomes

    def normal_session(self) -> None:
        s = self.session("normal")
        try:
            self._normal(s)
        finally:
            s.close()

    def _normal(self, s: Session) -> None:
        try:
            hello = s.expect("HELLO", self.startup)
        except SessionError as e:
            self.record("handshake", False, str(e))
            return
        problems = self.hello_problems(s, hello)
        self.record("handshake", not problems, "; ".join(problems) or
                    f"HELLO from {hello.data.get('solver')!r}: {self.interface_size(hello)} "
                    f"{'nodes' if self.role == 'structure' else 'points'} of {hello.data['bodies']}")
        if problems:
            return
        size = self.interface_size(hello)
        history: list[tuple[float, dict]] = []
        steps: list[tuple[float, float]] = []  # (sent, answered) of every ADVANCE
        repeat_at = 2
        repeat_outcome: tuple[bool, str] | None = None

        def advance(t: Time, scale: float = 1.0) -> dict:
            s.send("ADVANCE", t, self.advance_data(hello, t, scale))
            sent = time.monotonic()
            result = s.expect("RESULT", self.step, t)
            steps.append((sent, time.monotonic()))
            return self.result_fields(result, size)

        step_name = "known answer" if self.role == "structure" else "prescribed motion"
        try:
            s.send("CONFIG", Time(), self.config_data())
            if self.role == "structure":
                initial = self.result_fields(s.expect("RESULT", self.step, Time()), size)
                at_rest = max(float(np.max(np.abs(v))) for v in initial.values())
                self.record("initial state", at_rest == 0.0,
                            "CONFIG answered by RESULT at time 0, " + ("at rest" if at_rest == 0.0 else
                            f"but not at rest (largest value {at_rest:g}) with no load and no gravity in the case"))
            s.idle(0.6)  # a pause: heartbeats go on while nothing else does
            for n in range(1, self.windows + 1):
                answers = [advance(t) for t in self.window_times(n)]
                if n == repeat_at and self.repeat:
                    what = "load" if self.role == "structure" else "motion"
                    try:
                        for t in self.window_times(n, 1):
                            advance(t, scale=3.0)
                        again = [advance(t) for t in self.window_times(n, 2)]
                        same = all(np.array_equal(a[key], b[key]) for a, b in zip(answers, again) for key in a)
                        repeat_outcome = (same, f"window {n} run as iter 0, 1 (another {what}) and 2 (iter 0's): "
                                          + ("iter 2 is bit for bit iter 0" if same else "iter 2 differs from iter 0"))
                    except SessionError as e:
                        repeat_outcome = (False, f"window {n} repeated (iter 1): {e}")
                        raise
                history.append((n * self.window_ticks * SECONDS_PER_TICK, answers[-1]))
            if self.role == "structure":
                nodes, body = hello.data["nodes"]["position"], hello.data["nodes"]["body"]
                self.record(step_name, *self.model.judge(history, nodes, body))
            else:
                biggest = max(float(np.max(np.abs(h["pressure"]))) for _, h in history)
                self.record(step_name, True, f"{self.windows} windows of {self.k} substeps of a heave of "
                            f"{HeaveMotion().amplitude:g} m: finite pressures of {size} points, largest |p| {biggest:.4g} Pa")
        except SessionError as e:
            self.record(step_name, False, f"after {len(history)} windows: {e}")
            if repeat_outcome:
                self.record("repeated window", *repeat_outcome)
            return
        if self.repeat:
            self.record("repeated window", *(repeat_outcome or (False, "not reached")))
        else:
            self.record("repeated window", True, "not run here (--no-repeat): see 'repeat refused'")
        self.liveness(s, steps)
        end = Time(window=self.windows, tick=self.windows * self.window_ticks)
        try:
            s.send("BYE", end)
            s.expect("BYE", self.step)
            rc = s.wait_exit(10.0)
            self.record("shutdown", rc == 0, "BYE answered with BYE, " +
                        ("exit 0" if rc == 0 else "still running 10 s later" if rc is None else f"but exit {rc}"))
        except SessionError as e:
            self.record("shutdown", False, str(e))
        self.envelopes(s)

    def hello_problems(self, s: Session, hello: Message) -> list[str]:
        p, d = [], hello.data
        if s.identity != self.role.encode():
            p.append(f"routing id {s.identity!r}: expected {self.role!r}")
        if hello.time != Time():
            p.append(f"time {hello.time}: expected all zeros")
        if d.get("role") != self.role:
            p.append(f"data.role = {d.get('role')!r}: expected {self.role!r}")
        if not isinstance(d.get("solver"), str):
            p.append("data.solver: missing or not a string")
        bodies = d.get("bodies")
        if not (isinstance(bodies, list) and bodies and all(isinstance(b, str) for b in bodies)):
            return p + ["data.bodies: expected a list of body names"]
        key = "nodes" if self.role == "structure" else "points"
        group = d.get(key)
        if not isinstance(group, dict):
            return p + [f"data.{key}: missing or not a map (data.{key}.position is data.{key} -> position)"]
        position = group.get("position")
        if not (isinstance(position, np.ndarray) and position.ndim == 2 and position.shape[1] == 2 and len(position)):
            return p + [f"data.{key}.position: expected a float array [n, 2]"]
        n = len(position)
        body = group.get("body")
        if not (isinstance(body, list) and len(body) == n and all(isinstance(b, int) and 0 <= b < len(bodies) for b in body)):
            p.append(f"data.{key}.body: expected {n} indices into data.bodies")
        if self.role == "structure":
            if d.get("dofs") != ["u", "v", "theta"]:
                p.append(f"data.dofs = {d.get('dofs')!r}: expected ['u', 'v', 'theta']")
        else:
            for name, shape in (("normal", (n, 2)), ("area", (n,))):
                value = group.get(name)
                if not (isinstance(value, np.ndarray) and value.shape == shape and np.all(np.isfinite(value))):
                    p.append(f"data.points.{name}: expected a finite float array {list(shape)}")
        if not np.all(np.isfinite(position)):
            p.append(f"data.{key}.position: not finite")
        return p

    def result_fields(self, result: Message, size: int) -> dict:
        names = ("displacement", "velocity", "acceleration") if self.role == "structure" else ("pressure",)
        shape = (size, 3) if self.role == "structure" else (size,)
        out = {}
        for name in names:
            value = result.data.get(name)
            if not (isinstance(value, np.ndarray) and value.shape == shape):
                raise SessionError(f"RESULT at {result.time}: data.{name}: expected a float array {list(shape)}"
                                   + (f" (data: {result.data})" if "failed" in result.data else ""))
            if not np.all(np.isfinite(value)):
                raise SessionError(f"RESULT at {result.time}: data.{name}: not finite")
            out[name] = value
        return out

    def liveness(self, s: Session, steps: list[tuple[float, float]]) -> None:
        arrivals = [a.at for a in s.arrivals]
        beats = [a.at for a in s.arrivals if a.message and a.message.type == "HEARTBEAT"]
        gap = max((b - a for a, b in zip(arrivals, arrivals[1:])), default=math.inf)
        longest = max((b - a for a, b in steps), default=0.0)
        during = sum(1 for t in beats for a, b in steps if a < t < b)
        allowed = max(10 * self.heartbeat, 1.0)
        span = arrivals[-1] - arrivals[0] if arrivals else 0.0
        enough = len(beats) >= span / self.heartbeat / 3
        ok = enough and gap <= allowed and (longest < 3 * self.heartbeat or during > 0)
        self.record("heartbeats", ok, f"{len(beats)} heartbeats in {span:.2f} s (every {self.heartbeat:g} s asked), "
                    f"longest silence "
                    f"{gap:.3f} s (allowed {allowed:g} s); longest step {longest:.3f} s, {during} heartbeats during steps")

    def envelopes(self, s: Session) -> None:
        problems = []
        for i, a in enumerate(s.arrivals):
            m = a.message
            if m is None:
                problems.append(f"message {i}: {a.error}")
            elif m.seq != i and not any("seq" in p for p in problems):
                problems.append(f"message {i} ({m.type}) has seq {m.seq}: a solver counts its messages 0, 1, 2, ... "
                                "heartbeats included")
            elif m is not None and m.sender != self.role and not any("sender" in p for p in problems):
                problems.append(f"message {i}: sender {m.sender!r}")
            elif m is not None and encode(m) != a.payload and not any("canonical" in p for p in problems):
                problems.append(f"message {i} ({m.type}) is not in the canonical encoding (SPEC.md)")
        self.record("envelopes", not problems, "; ".join(problems) or
                    f"{len(s.arrivals)} messages: seq 0 to {len(s.arrivals) - 1}, sender {self.role!r}, canonical bytes")

    # --- faults --------------------------------------------------------------------------------------------------
    def fault_sessions(self) -> None:
        array = "force" if self.role == "structure" else "position"
        faults = [
            ("wrong version", "hello", lambda s, h: s.send_raw(self.raw_config(proto=2)), ("proto",)),
            ("missing envelope field", "hello", lambda s, h: s.send_raw(self.raw_config(drop="time")), ("time",)),
            ("missing data field", "hello", lambda s, h: s.send("CONFIG", Time(), self.config_data(drop="dt")),
             ("dt",)),
            ("not msgpack", "hello", lambda s, h: s.send_raw(b"\xc1 this is not msgpack"), ("message",)),
            ("trailing bytes", "hello", lambda s, h: s.send_raw(self.raw_config() + b"\xc0"), ("message",)),
            ("hostile size prefix", "hello", lambda s, h: s.send_raw(self.hostile_config()), ("message",)),
            ("unexpected type", "config", lambda s, h: s.send("HELLO", Time(), {}), ("type",)),
            ("array bytes", "config", lambda s, h: s.send_raw(self.raw_advance(h, f64le_bytes=40)), (f"data.{array}",)),
            ("wrong shape", "config",
             lambda s, h: s.send("ADVANCE", self.window_times(1)[0],
                                 self.advance_data(h, self.window_times(1)[0], rows=self.interface_size(h) + 1)),
             (array, "velocity")),
            ("oversized array", "config",
             lambda s, h: s.send("ADVANCE", self.window_times(1)[0],
                                 self.advance_data(h, self.window_times(1)[0], rows=400_000)), (array, "velocity")),
            ("window going back", "windows", lambda s, h: s.send("ADVANCE", self.window_times(1)[0],
                                                                self.advance_data(h, self.window_times(1)[0])),
             ("time.",)),
        ]
        if not self.repeat:
            faults.append(("repeat refused", "window1",
                           lambda s, h: s.send("ADVANCE", self.window_times(1, 1)[0],
                                               self.advance_data(h, self.window_times(1, 1)[0])), ("time.iter",)))
        for name, stage, inject, fields in faults:
            self.fault(name, stage, inject, fields)
        self.coupler_abort()
        self.silent_coupler()

    def raw_config(self, proto: int = 1, drop: str = "") -> bytes:
        envelope = {"data": self.config_data(), "proto": proto, "sender": "coupler", "seq": 0,
                    "time": {"iter": 0, "substep": 0, "tick": 0, "window": 0}, "type": "CONFIG"}
        envelope.pop(drop, None)
        return msgpack.packb(envelope, use_bin_type=True)

    @staticmethod
    def hostile_config() -> bytes:
        # A bin that says it holds 4 GB, then 16 bytes: a decoder must not allocate what the prefix says.
        return b"\x86" + msgpack.packb("data") + b"\x81" + msgpack.packb("x") + b"\xc6\xff\xff\xff\xf0" + bytes(16)

    def raw_advance(self, hello: Message, f64le_bytes: int) -> bytes:
        t = self.window_times(1)[0]
        data = {key: {"f64le": value.tobytes(), "shape": list(value.shape)}
                for key, value in self.advance_data(hello, t).items()}
        first = "force" if self.role == "structure" else "position"
        data[first]["f64le"] = bytes(f64le_bytes)
        envelope = {"data": data, "proto": 1, "sender": "coupler", "seq": 1,
                    "time": {"iter": t.iter, "substep": t.substep, "tick": t.tick, "window": t.window},
                    "type": "ADVANCE"}
        return msgpack.packb(envelope, use_bin_type=True)

    def prepare(self, s: Session, stage: str) -> Message:
        hello = s.expect("HELLO", self.startup)
        if stage != "hello":
            self.configure(s)
        if stage in ("windows", "window1"):
            for n in (1, 2) if stage == "windows" else (1,):
                for t in self.window_times(n):
                    s.send("ADVANCE", t, self.advance_data(hello, t))
                    s.expect("RESULT", self.step, t)
        return hello

    def fault(self, name: str, stage: str, inject, fields: tuple[str, ...]) -> None:
        s = self.session(name.replace(" ", "-"))
        try:
            hello = self.prepare(s, stage)
            inject(s, hello)
            answer = s.receive(self.step, "ABORT")
            if answer.type != "ABORT":
                raise SessionError(f"answered {answer.type} {answer.data if answer.type == 'RESULT' else ''}, not ABORT")
            reason = str(answer.data.get("reason", ""))
            rc = s.wait_exit(10.0)
            named = any(f in reason for f in fields)
            ok = named and rc is not None and rc > 0
            self.record(name, ok, f"ABORT {reason!r}" + ("" if named else f" does not name {' or '.join(fields)}")
                        + (", still running 10 s later" if rc is None else f", exit {rc}"
                           + (" (a signal: it crashed)" if rc < 0 else " (should be non-zero)" if rc == 0 else "")))
        except SessionError as e:
            self.record(name, False, str(e))
        finally:
            s.close()

    def coupler_abort(self) -> None:
        s = self.session("coupler-abort")
        reason = "conformance suite: stopping here"
        try:
            self.prepare(s, "config")
            s.send("ABORT", Time(), {"reason": reason})
            rc = s.wait_exit(10.0)
            printed = reason in s.output()
            ok = rc is not None and rc > 0 and printed
            self.record("abort from the coupler", ok, ("still running 10 s after ABORT" if rc is None else
                        f"exit {rc}") + (", printing the reason" if printed else ", without printing the reason"))
        except SessionError as e:
            self.record("abort from the coupler", False, str(e))
        finally:
            s.close()

    def silent_coupler(self) -> None:
        silence = 1.0
        s = self.session("silent-coupler", silence=silence)
        try:
            self.prepare(s, "config")
            s.beating = False
            quiet = time.monotonic()
            rc = s.wait_exit(silence + 5.0)
            took = time.monotonic() - quiet
            lines = s.output().strip().splitlines()
            said = [line for line in lines if "silen" in line] or lines  # not a library's farewell banner
            ok = rc is not None and rc > 0 and took <= silence + 2.0 and bool(said)
            self.record("silent coupler", ok, (f"still running {took:.1f} s" if rc is None else
                        f"exit {rc} {took:.2f} s after the coupler went quiet (--silence {silence:g}; allowed "
                        f"{silence + 2.0:g} s)") + (f", saying {said[-1]!r}" if said else ", saying nothing"))
        except SessionError as e:
            self.record("silent coupler", False, str(e))
        finally:
            s.close()
