"""The suite's side of a session: it plays the coupler (one ROUTER socket, heartbeats while it waits) for one
participant process started with the launcher's command line (SPEC.md, "Writing a participant")."""

from __future__ import annotations

import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import zmq

from mpsfem_protocol import Message, ProtocolError, Time, decode
from mpsfem_protocol.coupler_socket import CouplerSocket


class SessionError(Exception):
    """The participant did not do what the check waited for (the message says what happened instead)."""


@dataclass
class Arrival:
    at: float  # time.monotonic() when it arrived
    payload: bytes
    message: Message | None  # None: it did not decode
    error: str = ""


class Session:
    """One participant process and the coupler's socket it talks to."""

    def __init__(self, command: list[str], role: str, case: Path, output: Path, heartbeat: float = 0.1,
                 silence: float = 3.0, step_timeout: float = 60.0):
        self.role, self.heartbeat = role, heartbeat
        self.socket = CouplerSocket(linger_ms=0)
        output.mkdir(parents=True, exist_ok=True)
        self.log_path = output.parent / f"{output.name}.log"
        self._log = open(self.log_path, "wb")
        self.command = [*command, "--case", str(case), "--output", str(output), "--endpoint", self.socket.endpoint,
                        "--heartbeat", f"{heartbeat:g}", "--silence", f"{silence:g}", "--step-timeout", f"{step_timeout:g}"]
        self.process = subprocess.Popen(self.command, stdout=self._log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        self.arrivals: list[Arrival] = []
        self.identity: bytes | None = None
        self.next_beat = time.monotonic()
        self.beating = True

    # --- sending -------------------------------------------------------------------------------------------------
    def send(self, kind: str, t: Time | None = None, data: dict | None = None) -> None:
        self._guarded(lambda peer: self.socket.send(peer, kind, t, data))

    def send_raw(self, payload: bytes) -> None:
        self._guarded(lambda peer: self.socket.send_raw(peer, payload))

    def _guarded(self, send) -> None:
        try:
            send(self.identity or self.role.encode())
        except zmq.ZMQError as e:
            raise SessionError(f"cannot send to the participant ({e}): its connection is gone") from None

    def _beat(self) -> None:
        if self.beating and self.identity is not None and time.monotonic() >= self.next_beat:
            try:
                self.send("HEARTBEAT")
            except SessionError:
                pass
            self.next_beat = time.monotonic() + self.heartbeat

    # --- receiving -----------------------------------------------------------------------------------------------
    def receive(self, timeout: float, what: str = "a message") -> Message:
        """The next message that is not a heartbeat; heartbeats go out meanwhile (unless `beating` is off)."""
        deadline = time.monotonic() + timeout
        while True:
            self._beat()
            now = time.monotonic()
            if now >= deadline:
                raise SessionError(f"no {what} within {timeout:g} s{self._exit_note()}")
            arrived = self.socket.receive(min(deadline - now, self.heartbeat / 2))
            if arrived is not None:
                identity, payload = arrived
                self.identity = self.identity or identity
                try:
                    message = decode(payload)
                except ProtocolError as e:
                    self.arrivals.append(Arrival(time.monotonic(), payload, None, str(e)))
                    raise SessionError(f"it sent a message that does not decode: {e}") from None
                self.arrivals.append(Arrival(time.monotonic(), payload, message))
                if message.type != "HEARTBEAT":
                    return message
            elif self.process.poll() is not None:
                raise SessionError(f"no {what}{self._exit_note()}")

    def idle(self, seconds: float) -> None:
        """Waits, sending heartbeats; anything but a heartbeat meanwhile is an error."""
        try:
            message = self.receive(seconds)
        except SessionError:
            return
        raise SessionError(f"sent {message.type} unasked{': ' + str(message.data.get('reason')) if message.type == 'ABORT' else ''}")

    def expect(self, kind: str, timeout: float, t: Time | None = None) -> Message:
        message = self.receive(timeout, kind)
        if message.type != kind:
            reason = f": {message.data.get('reason')}" if message.type == "ABORT" else ""
            raise SessionError(f"expected {kind}, got {message.type}{reason}")
        if t is not None and message.time != t:
            raise SessionError(f"{kind} at time {message.time}, expected {t} (the ADVANCE's)")
        return message

    def wait_exit(self, timeout: float) -> int | None:
        """The exit code, or None when it is still running after `timeout` (messages keep being read)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                return self.process.returncode
            try:
                self.receive(min(0.05, max(deadline - time.monotonic(), 0.001)))
            except SessionError:
                pass
        return self.process.poll()

    def _exit_note(self) -> str:
        rc = self.process.poll()
        return "" if rc is None else f" (it exited with {rc}: {self.tail()})"

    def tail(self, lines: int = 3) -> str:
        self._log.flush()
        text = self.log_path.read_text(errors="replace").strip().splitlines()
        return " | ".join(text[-lines:]) if text else "no output"

    def output(self) -> str:
        self._log.flush()
        return self.log_path.read_text(errors="replace")

    def close(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()
        self._log.close()
        self.socket.close()
