"""`./mpsfem replay fluid RUN`: test the fluid alone on a run's recorded structure motion.

A player stands in for the coupler and the structure. It starts RUN's fluid participant as the launcher does
(RUN/case.toml, the case's liveness settings, its log in OUTPUT/logs/fluid.log) into a fresh output folder, and
speaks the protocol to it (protocol/SPEC.md) from the coupler's side: it answers the fluid's HELLO with the CONFIG
the coupler sent, then sends every fluid ADVANCE of RUN/interface.h5 in the recorded order (with implicit
coupling, every pass over a window, so the fluid returns to the window's start as it did in the run), collects
the RESULTs, and ends with BYE. The interface pressures are then compared with the recorded ones: bit for bit on
the same build and thread count (the fluid's OpenMP reductions depend on the number of threads: OMP_NUM_THREADS),
else the largest difference and the window where it starts.
"""

from __future__ import annotations

import math
import os
import shutil
import time as _time
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mpsfem_protocol import Message, ProtocolError, Time, decode
from mpsfem_protocol.coupler_socket import CouplerSocket

from .processes import Process
from .recording import RecordingError, Run, case_coupling, compare, describe, open_run, say, verdict

DEFAULT_TOLERANCE = 0.0  # relative to the largest recorded pressure: 0 is bit for bit


class PlayerError(Exception):
    """The fluid did not follow the recording (it died, aborted, answered out of turn or could not take a step
    the run's fluid took)."""


@dataclass
class Recorded:
    """What the player sends and what it compares with, from RUN/interface.h5."""

    dt_ticks: int
    substeps: int
    seconds_per_tick: float
    points: np.ndarray  # [n, 2], the fluid's HELLO
    window: np.ndarray  # [S], per fluid ADVANCE
    substep: np.ndarray
    iter: np.ndarray
    tick: np.ndarray
    position: np.ndarray  # [S, n, 2]
    velocity: np.ndarray
    pressure: np.ndarray  # [S, n], NaN where the fluid could not take the pass

    @property
    def window_ticks(self) -> int:
        return self.dt_ticks * self.substeps


def read_recording(r: Run) -> Recorded:
    with r.open() as f:
        if "fluid/advance/position" not in f:
            raise RecordingError(f"{r.recording}: no fluid ADVANCEs recorded (the run had [coupling] record = "
                                 "\"windows\"): nothing to drive the fluid with")
        rec = Recorded(int(f.attrs["fluid_dt_ticks"]), int(f.attrs["substeps"]), float(f.attrs["seconds_per_tick"]),
                       f["fluid/points/position"][()],
                       *(f[f"fluid/advance/{name}"][()] for name in ("window", "substep", "iter", "tick")),
                       f["fluid/advance/position"][()], f["fluid/advance/velocity"][()], f["fluid/result/pressure"][()])
    if np.isnan(rec.position).any() or np.isnan(rec.velocity).any():
        raise RecordingError(f"{r.recording}: fluid/advance/position or velocity holds NaN rows (a packed record "
                             "leaves them out): the fluid cannot be driven from it")
    rows = min(rec.tick.shape[0], rec.pressure.shape[0])
    if rows < rec.tick.shape[0]:  # a run killed between an ADVANCE and its RESULT: the rows with both
        say(f"{r.recording}: {rec.tick.shape[0]} fluid ADVANCEs but {rec.pressure.shape[0]} RESULTs: replaying "
            f"the first {rows}")
        for name in ("window", "substep", "iter", "tick", "position", "velocity", "pressure"):
            setattr(rec, name, getattr(rec, name)[:rows])
    return rec


def end_ticks(case: Path, rec: Recorded) -> int:
    """The run's end as the coupler computed it (coupler/src/settings.cpp): enough windows to reach [time] end."""
    with open(case, "rb") as f:
        end = float(tomllib.load(f).get("time", {}).get("end", 0.0))
    dt = rec.dt_ticks * rec.seconds_per_tick
    windows = math.ceil(end / (dt * rec.substeps) - 1e-9)
    return max(windows, int(rec.window.max(initial=0))) * rec.window_ticks


class Player:
    """The coupler's side of one connection: a ROUTER on loopback, heartbeats while it waits."""

    def __init__(self, heartbeat_s: float, silence_s: float, step_s: float, startup_s: float):
        self.heartbeat_s, self.silence_s, self.step_s, self.startup_s = heartbeat_s, silence_s, step_s, startup_s
        self.socket = CouplerSocket(linger_ms=500)
        self.endpoint = self.socket.endpoint
        self.connected = False
        self.next_beat = 0.0
        self.fluid: Process | None = None
        self.rows_done = 0  # the recorded ADVANCEs the fluid has answered

    def send(self, kind: str, time: Time | None = None, data: dict | None = None) -> None:
        self.socket.send(b"fluid", kind, time, data)

    def receive(self, timeout_s: float, what: str) -> Message:
        """The fluid's next message other than a heartbeat; ABORT, silence, death or a timeout raise PlayerError."""
        deadline = _time.monotonic() + timeout_s
        last_heard = _time.monotonic()
        while True:
            now = _time.monotonic()
            if self.connected and now >= self.next_beat:
                self.send("HEARTBEAT")
                self.next_beat = now + self.heartbeat_s
            if self.fluid is not None and self.fluid.poll() is not None and not self.socket.router.poll(0):
                raise PlayerError(f"the fluid stopped ({self.fluid.describe_exit()}) while the player waited "
                                  f"for {what}")
            if now > deadline:
                raise PlayerError(f"no {what} from the fluid within {timeout_s:g} s")
            if self.connected and now - last_heard > self.silence_s:
                raise PlayerError(f"the fluid was silent for {self.silence_s:g} s while the player waited for {what}")
            arrived = self.socket.receive(min(self.heartbeat_s, 0.1))
            if arrived is None:
                continue
            sender, payload = arrived
            last_heard = _time.monotonic()
            if sender != b"fluid":
                raise PlayerError(f"a message from {sender!r}: only the fluid takes part in a fluid replay")
            try:
                message = decode(payload)
            except ProtocolError as e:
                self.send("ABORT", data={"reason": f"malformed message: {e}"})
                raise PlayerError(f"malformed message from the fluid: {e}") from None
            self.connected = True
            if message.type == "HEARTBEAT":
                continue
            if message.type == "ABORT":
                raise PlayerError(f"the fluid aborted: {message.data.get('reason', 'no reason given')}")
            return message

    def close(self) -> None:
        self.socket.close()


def _where(rec: Recorded, row: int) -> str:
    return (f"window {rec.window[row]} (pass {rec.iter[row] + 1}, substep {rec.substep[row]}, "
            f"t = {rec.tick[row] * rec.seconds_per_tick:.6g} s)")


def _play(player: Player, rec: Recorded, end: int, replayed: np.ndarray) -> int:
    """Drives the fluid through the recording; fills `replayed` row by row and returns the rows it got."""
    hello = player.receive(player.startup_s, "HELLO")
    if hello.type != "HELLO":
        raise PlayerError(f"expected HELLO, got {hello.type}")
    position = np.asarray(hello.data.get("points", {}).get("position", np.zeros((0, 2))))
    if position.shape != rec.points.shape or not np.array_equal(position, rec.points):
        raise PlayerError(f"the fluid's interface points ({position.shape[0]} in its HELLO) are not the recorded ones "
                          f"({rec.points.shape[0]}): the case or the fluid's particle generation changed")
    dt = float(rec.dt_ticks) * rec.seconds_per_tick  # as the coupler computes it
    player.send("CONFIG", Time(), {"dt": dt, "dt_ticks": rec.dt_ticks, "substeps": rec.substeps, "end_ticks": end})
    for row in range(rec.tick.shape[0]):
        t = Time(int(rec.window[row]), int(rec.substep[row]), int(rec.iter[row]), int(rec.tick[row]))
        player.send("ADVANCE", t, {"position": rec.position[row], "velocity": rec.velocity[row]})
        result = player.receive(player.step_s, f"the RESULT of {_where(rec, row)}")
        if result.type != "RESULT" or result.time != t:
            raise PlayerError(f"expected the RESULT of {_where(rec, row)}, got {result.type} at {result.time}")
        if "failed" in result.data:
            replayed[row] = np.nan
            if not np.isnan(rec.pressure[row]).all():
                raise PlayerError(f"the fluid could not take {_where(rec, row)}, which the run's fluid took: "
                                  f"{result.data['failed']}")
            player.rows_done = row + 1
            continue
        pressure = np.asarray(result.data.get("pressure", np.zeros(0)))
        if pressure.shape != rec.pressure.shape[1:]:
            raise PlayerError(f"the RESULT of {_where(rec, row)}: pressure of shape {list(pressure.shape)}, "
                              f"expected {list(rec.pressure.shape[1:])}")
        replayed[row] = pressure
        player.rows_done = row + 1
    player.send("BYE", Time(int(rec.window.max(initial=0)), 0, 0, end))
    while True:
        bye = player.receive(10.0, "BYE")
        if bye.type == "BYE":
            return rec.tick.shape[0]


def replay_fluid(run: Path, output: Path | None, tolerance: float | None = None) -> int:
    tolerance = DEFAULT_TOLERANCE if tolerance is None else tolerance
    try:
        r = open_run(run, output or run / "replay-fluid")
        rec = read_recording(r)
    except RecordingError as e:
        say(str(e))
        return 2
    out = r.scene.output
    # A fresh folder: the fluid's output of an earlier replay must not be taken for this one's.
    if out.exists() and (out / "replay-fluid.txt").exists():
        shutil.rmtree(out)
    elif out.exists() and any(out.iterdir()):
        say(f"{out}: not empty and not an earlier fluid replay's folder: give another --output")
        return 2
    out.mkdir(parents=True, exist_ok=True)
    (out / "replay-fluid.txt").write_text(f"./mpsfem replay fluid {run}: the fluid's output of the replay\n")
    coupling = case_coupling(r.case)
    player = Player(float(coupling.get("heartbeat", 0.25)), float(coupling.get("silence_timeout", 3.0)),
                    float(coupling.get("step_timeout", 600.0)), float(coupling.get("startup_timeout", 60.0)))
    flags = ["--endpoint", player.endpoint, "--heartbeat", str(player.heartbeat_s), "--silence", str(player.silence_s),
             "--step-timeout", str(player.step_s)]
    command = [*r.scene.fluid, "--case", str(r.case), "--output", str(out), *flags]
    replayed = np.full_like(rec.pressure, np.nan)
    started = _time.monotonic()
    fluid = Process("fluid", command, out / "logs" / "fluid.log", program=r.scene.fluid_solver)
    player.fluid = fluid
    try:
        _play(player, rec, end_ticks(r.case, rec), replayed)
        fluid.popen.wait(timeout=30)
    except PlayerError as e:
        done = player.rows_done
        if done:  # where the answers had parted before the fluid stopped following the recording
            c = compare("pressure", "Pa", rec.pressure[:done], replayed[:done], tolerance)
            print(f"the first {done} fluid steps of {run}, before the replay stopped: {verdict([c], tolerance)}")
            print(describe(c, [_where(rec, i) for i in range(done)], tolerance))
        say(f"the fluid replay of {run} stopped: {e}")
        say(f"the fluid's log: {fluid.log}")
        return 1
    except KeyboardInterrupt:
        say("interrupted")
        return 130
    finally:
        fluid.stop()
        fluid.finish_log()
        player.close()
    if fluid.popen.returncode != 0:
        say(f"the fluid ended with {fluid.describe_exit()} after the replay (its log: {fluid.log})")
        return 1
    comparison = compare("pressure", "Pa", rec.pressure, replayed, tolerance)
    outcome = verdict([comparison], tolerance)
    rows = rec.tick.shape[0]
    windows = len(np.unique(rec.window))
    passes = len(set(zip(rec.window.tolist(), rec.iter.tolist())))
    print(f"replayed {rows} fluid steps of {run} ({windows} windows in {passes} passes) in "
          f"{_time.monotonic() - started:.1f} s: {outcome}")
    print(describe(comparison, [_where(rec, i) for i in range(rows)], tolerance))
    if outcome.startswith("DIFFERENT"):
        threads = os.environ.get("OMP_NUM_THREADS")
        ran = f"OMP_NUM_THREADS={threads}" if threads else "OMP_NUM_THREADS unset (a thread per core)"
        print(f"  (the replay ran with {ran}; the fluid's answer depends on the thread count, which a run does not "
              "record: replay with the run's to compare bit for bit)")
    return 0 if not outcome.startswith("DIFFERENT") else 1
