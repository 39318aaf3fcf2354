"""The mpsfem wire protocol in Python (protocol/SPEC.md is the contract).

`codec` encodes and decodes messages byte-for-byte like the C++ library;
`participant` is the solver side (a DEALER with a heartbeat thread).
"""

from .codec import (
    PROTOCOL_VERSION,
    SECONDS_PER_TICK,
    TYPES,
    Message,
    ProtocolError,
    Time,
    decode,
    encode,
    require,
)
from .participant import Participant, PeerLost, StepFailed, serve

__all__ = [
    "PROTOCOL_VERSION",
    "SECONDS_PER_TICK",
    "TYPES",
    "Message",
    "Participant",
    "PeerLost",
    "ProtocolError",
    "StepFailed",
    "Time",
    "decode",
    "encode",
    "require",
    "serve",
]
