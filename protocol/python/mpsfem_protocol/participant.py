"""Solver side of the protocol in Python, mirroring the C++ Participant.

A background thread owns the DEALER socket: it stamps sequence numbers, sends what
the solver queues, sends heartbeats, and watches the coupler's heartbeats, so a dead
coupler is noticed even while the solver computes.
"""

from __future__ import annotations

import collections
import sys
import threading
import time as _time
from typing import Callable

import zmq

from .codec import Message, ProtocolError, Time, decode, encode


class PeerLost(RuntimeError):
    """The coupler went silent or sent ABORT."""


class Participant:
    def __init__(self, endpoint: str, role: str, heartbeat_s: float = 0.25, silence_s: float = 3.0):
        self.role = role
        self._heartbeat_s = heartbeat_s
        self._silence_s = silence_s
        self._context = zmq.Context()
        self._wake_address = f"inproc://wake-{id(self)}"
        self._wake = self._context.socket(zmq.PAIR)
        self._wake.bind(self._wake_address)
        self._outbox: collections.deque[Message] = collections.deque()
        self._inbox: collections.deque[object] = collections.deque()
        self._lock = threading.Lock()
        self._arrived = threading.Condition(self._lock)
        self._stopping = False
        dealer = self._context.socket(zmq.DEALER)
        dealer.setsockopt(zmq.ROUTING_ID, role.encode())
        dealer.setsockopt(zmq.LINGER, 500)
        dealer.connect(endpoint)
        self._thread = threading.Thread(target=self._run, args=(dealer,), daemon=True)
        self._thread.start()

    def send(self, kind: str, time: Time | None = None, data: dict | None = None) -> None:
        with self._lock:
            self._outbox.append(Message(kind, 0, self.role, time or Time(), data or {}))
        self._wake.send(b"w")

    def send_raw(self, payload: bytes) -> None:
        """Sends bytes as they are (for fault-injection tests)."""
        with self._lock:
            self._outbox.append(payload)
        self._wake.send(b"w")

    def receive(self) -> Message:
        with self._arrived:
            self._arrived.wait_for(lambda: self._inbox)
            item = self._inbox.popleft()
        if isinstance(item, (PeerLost, ProtocolError)):
            raise item
        if item.type == "ABORT":
            raise PeerLost(f"aborted by the coupler: {item.data.get('reason', 'no reason given')}")
        return item

    def close(self) -> None:
        with self._lock:
            self._stopping = True
        self._wake.send(b"w")
        self._thread.join()
        self._wake.close(linger=0)
        self._context.term()

    def _push(self, item: object) -> None:
        with self._arrived:
            self._inbox.append(item)
            self._arrived.notify()

    def _run(self, dealer: zmq.Socket) -> None:
        wake = self._context.socket(zmq.PAIR)
        wake.connect(self._wake_address)
        poller = zmq.Poller()
        poller.register(dealer, zmq.POLLIN)
        poller.register(wake, zmq.POLLIN)
        seq = 0
        last_heard = next_beat = _time.monotonic()
        reported_lost = False

        def send(item) -> None:
            nonlocal seq
            if isinstance(item, bytes):
                dealer.send(item)
            else:
                item.seq, item.sender = seq, self.role
                dealer.send(encode(item))
            seq += 1

        while True:
            with self._lock:
                pending, stop = list(self._outbox), self._stopping
                self._outbox.clear()
            for item in pending:
                send(item)
            if stop:
                dealer.close()
                wake.close(linger=0)
                return
            now = _time.monotonic()
            if now >= next_beat:
                send(Message("HEARTBEAT"))
                next_beat = now + self._heartbeat_s
            if not reported_lost and now - last_heard > self._silence_s:
                reported_lost = True
                self._push(PeerLost(f"coupler silent for {self._silence_s:.1f} s (killed or hung)"))
            events = dict(poller.poll(max(0, int((next_beat - _time.monotonic()) * 1000))))
            if wake in events:
                while wake.poll(0):
                    wake.recv()
            if dealer in events:
                while dealer.poll(0):
                    payload = dealer.recv()
                    last_heard = _time.monotonic()
                    try:
                        message = decode(payload)
                    except ProtocolError as e:
                        self._push(e)
                        continue
                    if message.type != "HEARTBEAT":
                        self._push(message)


class StepFailed(Exception):
    """Raised by a solver's `advance` when it cannot take the step from the motion it was given but can
    still go back to the window's start (SPEC.md, "A pass a solver cannot take"): `serve` answers a RESULT
    that carries only `failed` (the reason) and waits for the coupler to repeat the window or stop the run."""


def _cannot_repeat() -> None:
    raise ProtocolError(
        "time.iter", 'this solver cannot repeat a window (implicit coupling): run it with [coupling] scheme = "staggered"')


class _WindowTracker:
    """Which window and iteration the ADVANCEs are in; tells the solver when a window starts,
    is repeated or is accepted (SPEC.md, "Repeated windows")."""

    def __init__(self, accept: Callable[[], None], begin: Callable[[], None], repeat: Callable[[], None]):
        self.accept, self.begin, self.repeat = accept, begin, repeat
        self.started, self.window, self.iter = False, 0, 0

    def before(self, advance: Message) -> None:
        t = advance.time
        if t.window != self.window:
            if t.window < self.window:
                raise ProtocolError(
                    "time.window", f"= {t.window}: window {self.window} was already under way (windows only go forward)")
            if t.iter != 0 and t.substep != 0:  # the structure (substep 0) never sees a pass the fluid could not take
                raise ProtocolError("time.iter", f"= {t.iter}: a new window ({t.window}) starts at iteration 0")
            if self.started:
                self.accept()
            self.begin()
            self.started, self.window, self.iter = True, t.window, 0
        elif t.iter != self.iter:
            # Later passes may skip numbers: a pass the fluid could not take never reaches the structure.
            if t.iter < self.iter:
                raise ProtocolError("time.iter", f"= {t.iter} in window {self.window}: expected {self.iter} or later "
                                    "(iterations only go forward)")
            if t.substep > 1:
                raise ProtocolError("time.substep", f"= {t.substep}: a repeated window starts at substep 1")
            self.repeat()
            self.iter = t.iter

    def at_end(self) -> None:
        if self.started:
            self.accept()


def serve(
    participant: Participant,
    hello: dict,
    advance: Callable[[Message], dict],
    configure: Callable[[Message], dict | None] = lambda config: None,
    finish: Callable[[], None] = lambda: None,
    accept_window: Callable[[], None] = lambda: None,
    begin_window: Callable[[], None] = lambda: None,
    repeat_window: Callable[[], None] = _cannot_repeat,
) -> int:
    """HELLO -> CONFIG -> ADVANCE/RESULT ... -> BYE; returns the exit code (0 after BYE).
    Repeated windows (implicit coupling): `begin_window` before the first ADVANCE of each new window
    (remember the state), `repeat_window` before a repeated one (go back to it), `accept_window` when
    the window last computed is final (write its output). Closes the participant when done."""
    role = participant.role
    windows = _WindowTracker(accept_window, begin_window, repeat_window)

    def fail(what: str) -> int:
        print(f"{role}: {what}", file=sys.stderr, flush=True)
        return 3

    try:
        participant.send("HELLO", data=hello)
        config = participant.receive()
        if config.type != "CONFIG":
            raise ProtocolError("type", f"expected CONFIG after HELLO, got {config.type}")
        initial = configure(config)
        if initial is not None:
            participant.send("RESULT", config.time, initial)
        while True:
            message = participant.receive()
            if message.type == "BYE":
                windows.at_end()
                finish()
                participant.send("BYE", message.time)
                return 0
            if message.type != "ADVANCE":
                raise ProtocolError("type", f"expected ADVANCE or BYE, got {message.type}")
            windows.before(message)
            try:
                result = advance(message)
            except StepFailed as e:
                result = {"failed": str(e)}
            participant.send("RESULT", message.time, result)
    except PeerLost as e:
        return fail(str(e))
    except ProtocolError as e:
        participant.send("ABORT", data={"reason": f"malformed message from the coupler: {e}"})
        return fail(f"malformed message from the coupler: {e}")
    except Exception as e:  # the solver itself failed: tell the coupler why before leaving
        participant.send("ABORT", data={"reason": f"{type(e).__name__}: {e}"})
        return fail(f"{type(e).__name__}: {e}")
    finally:
        participant.close()
