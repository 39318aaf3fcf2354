"""The coupler's side of a loopback connection, for programs that stand in for the coupler (the conformance
suite, the fluid replay): one ROUTER socket, bound to a free port, and the coupler's message counter (SPEC.md:
`seq` counts every message the coupler sends, over all peers)."""

from __future__ import annotations

import zmq

from .codec import Message, Time, encode


class CouplerSocket:
    def __init__(self, linger_ms: int = 0):
        self.context = zmq.Context()
        self.router = self.context.socket(zmq.ROUTER)
        self.router.setsockopt(zmq.ROUTER_MANDATORY, 1)  # a send to a peer that is gone raises instead of vanishing
        self.router.setsockopt(zmq.LINGER, linger_ms)
        self.endpoint = f"tcp://127.0.0.1:{self.router.bind_to_random_port('tcp://127.0.0.1')}"
        self.seq = 0

    def send(self, peer: bytes, kind: str, t: Time | None = None, data: dict | None = None) -> None:
        self.send_raw(peer, encode(Message(kind, self.seq, "coupler", t or Time(), data or {})))

    def send_raw(self, peer: bytes, payload: bytes) -> None:
        self.seq += 1
        self.router.send_multipart([peer, payload])

    def receive(self, timeout_s: float) -> tuple[bytes, bytes] | None:
        """(sender, payload) of the next message within timeout_s (at least 1 ms), or None."""
        if not self.router.poll(int(max(1.0, timeout_s * 1000))):
            return None
        sender, payload = self.router.recv_multipart()
        return sender, payload

    def close(self) -> None:
        self.router.close()
        self.context.term()
