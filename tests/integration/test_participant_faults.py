"""The solver side of the protocol against a misbehaving coupler: a C++ participant
(the fake structure) and the Python one (the fake fluid) answer a malformed message
with an ABORT naming the fault and exit non-zero; a silent coupler is noticed."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
import zmq

from coupled_runs import DEMO, ROOT
from mpsfem_protocol import Message, Time, decode, encode

BUILD = Path(os.environ.get("MPSFEM_BUILD", ROOT / "build"))
PARTICIPANTS = {
    "structure": [str(BUILD / "tests" / "fake-structure")],
    "fluid": [sys.executable, str(ROOT / "tests" / "fakes" / "fake_fluid.py")],
}


@pytest.fixture(params=sorted(PARTICIPANTS))
def peer(request):
    role = request.param
    context = zmq.Context()
    router = context.socket(zmq.ROUTER)
    port = router.bind_to_random_port("tcp://127.0.0.1")
    process = subprocess.Popen(
        [*PARTICIPANTS[role], "--case", str(DEMO), "--endpoint", f"tcp://127.0.0.1:{port}", "--heartbeat", "0.1", "--silence", "1.0"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )
    yield role, router, process
    process.kill()
    process.wait()
    router.close(linger=0)
    context.term()


def receive(router, skip_heartbeats=True, timeout_s=10.0):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if router.poll(100):
            identity, payload = router.recv_multipart()
            message = decode(payload)
            if not (skip_heartbeats and message.type == "HEARTBEAT"):
                return identity, message
    raise AssertionError("no message")


def test_a_malformed_message_gets_an_abort_naming_the_field(peer):
    role, router, process = peer
    identity, hello = receive(router)
    assert identity == role.encode() and hello.type == "HELLO"
    wrong_version = encode(Message("CONFIG", 0, "coupler", Time(), {})).replace(b"\xa5proto\x01", b"\xa5proto\x02")
    router.send_multipart([identity, wrong_version])
    _, abort = receive(router)
    assert abort.type == "ABORT"
    assert "proto: version 2 is not supported" in abort.data["reason"]
    assert process.wait(timeout=10) != 0
    assert "proto: version 2 is not supported" in process.stdout.read()


def test_a_silent_coupler_is_noticed(peer):
    role, router, process = peer
    receive(router)  # HELLO; from now on the coupler says nothing
    started = time.monotonic()
    assert process.wait(timeout=10) != 0
    assert time.monotonic() - started < 1.0 + 2.0
    assert f"{role}: coupler silent for 1.0 s" in process.stdout.read()
