"""Canonical msgpack encoding of protocol messages, identical to the C++ codec.

Canonical form: every map's keys in bytewise ascending order, integers in their
shortest msgpack form, floats as float64, float arrays as {"f64le": bin, "shape": [..]}.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import msgpack
import numpy as np

PROTOCOL_VERSION = 1
# The tick's one definition, shared with the C++ protocol (which CMake generates from it).
TIME_BASE_FILE = Path(__file__).resolve().parents[2] / "time_base.toml"


def _ticks_per_second(file: Path) -> int:
    try:
        with open(file, "rb") as f:
            value = tomllib.load(f)["ticks_per_second"]
    except (OSError, tomllib.TOMLDecodeError, KeyError) as e:
        raise RuntimeError(f"{file}: ticks_per_second: cannot read it ({e!r})") from None
    if not (isinstance(value, int) and value > 0):
        raise RuntimeError(f"{file}: ticks_per_second: = {value!r}: expected a positive integer")
    return value


TICKS_PER_SECOND = _ticks_per_second(TIME_BASE_FILE)
SECONDS_PER_TICK = 1.0 / TICKS_PER_SECOND
TYPES = ("HELLO", "CONFIG", "ADVANCE", "RESULT", "HEARTBEAT", "ABORT", "BYE")
_ENVELOPE = ("data", "proto", "sender", "seq", "time", "type")
_TIME = ("iter", "substep", "tick", "window")
_INT64_MAX = 2**63 - 1


class ProtocolError(ValueError):
    """A bad message; `field` is the dotted path of the offending field."""

    def __init__(self, field_path: str, reason: str):
        super().__init__(f"{field_path}: {reason}")
        self.field = field_path
        self.reason = reason


@dataclass
class Time:
    window: int = 0
    substep: int = 0
    iter: int = 0
    tick: int = 0

    @property
    def seconds(self) -> float:
        return self.tick * SECONDS_PER_TICK


@dataclass
class Message:
    type: str
    seq: int = 0
    sender: str = ""
    time: Time = field(default_factory=Time)
    data: dict[str, Any] = field(default_factory=dict)


def _canonical(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        array = np.ascontiguousarray(value, dtype="<f8")
        return {"f64le": array.tobytes(), "shape": [int(n) for n in array.shape]}
    if isinstance(value, dict):
        for key in value:
            if not isinstance(key, str):
                raise TypeError(f"map keys must be strings, got {key!r}")
        return {key: _canonical(value[key]) for key in sorted(value, key=lambda k: k.encode())}
    if isinstance(value, (list, tuple)):
        return [_canonical(item) for item in value]
    if isinstance(value, (bool, str, float)) or value is None:
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    raise TypeError(f"cannot encode {type(value).__name__}")


def encode(message: Message) -> bytes:
    if message.type not in TYPES:
        raise ValueError(f"unknown message type {message.type!r}")
    t = message.time
    envelope = {
        "data": _canonical(message.data),
        "proto": PROTOCOL_VERSION,
        "sender": message.sender,
        "seq": int(message.seq),
        "time": {"iter": int(t.iter), "substep": int(t.substep), "tick": int(t.tick), "window": int(t.window)},
        "type": message.type,
    }
    return msgpack.packb(envelope, use_bin_type=True)


class _Pairs(list):
    """Map entries as decoded, before duplicate-key and array checks."""


def _pairs_hook(pairs):
    return _Pairs(pairs)


def _integer(value: Any, path: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ProtocolError(path, "expected an integer")
    if value > _INT64_MAX:
        raise ProtocolError(path, "integer out of range")
    return value


def _as_map(pairs: Any, path: str) -> dict[str, Any]:
    if not isinstance(pairs, _Pairs):
        raise ProtocolError(path, "expected a map")
    out: dict[str, Any] = {}
    for key, value in pairs:
        if not isinstance(key, str):
            raise ProtocolError(path, "map keys must be strings")
        if key in out:
            raise ProtocolError(f"{path}.{key}" if path else key, "duplicate key")
        out[key] = value
    return out


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _float_array(entries: dict[str, Any], path: str) -> np.ndarray:
    data, shape = entries["f64le"], entries["shape"]
    if not isinstance(data, bytes):
        raise ProtocolError(_join(path, "f64le"), "expected bin")
    if not isinstance(shape, list):
        raise ProtocolError(_join(path, "shape"), "expected an array of extents")
    extents = []
    for i, extent in enumerate(shape):
        item = f"{_join(path, 'shape')}[{i}]"
        extent = _integer(extent, item)
        if extent < 0:
            raise ProtocolError(item, "negative extent")
        extents.append(extent)
    count = int(np.prod(extents, dtype=object)) if extents else 1
    if count * 8 != len(data):
        raise ProtocolError(
            _join(path, "f64le"),
            f"{len(data)} bytes do not hold {count} float64 values of the given shape",
        )
    return np.frombuffer(data, dtype="<f8").reshape(extents).copy()


def _data_value(value: Any, path: str, depth: int, max_depth: int) -> Any:
    if depth > max_depth:
        raise ProtocolError(path, "nested too deeply")
    if isinstance(value, _Pairs):
        entries = _as_map(value, path)
        if set(entries) == {"f64le", "shape"}:
            return _float_array(entries, path)
        return {k: _data_value(v, _join(path, k), depth + 1, max_depth) for k, v in entries.items()}
    if isinstance(value, list):
        return [_data_value(v, f"{path}[{i}]", depth + 1, max_depth) for i, v in enumerate(value)]
    if isinstance(value, bytes):
        raise ProtocolError(path, "bin is only allowed as the f64le part of an array")
    if isinstance(value, msgpack.ExtType):
        raise ProtocolError(path, "unsupported msgpack type (ext)")
    if isinstance(value, int) and not isinstance(value, bool):
        return _integer(value, path)
    return value


def decode(payload: bytes, max_bytes: int = 1 << 30, max_depth: int = 16) -> Message:
    if len(payload) > max_bytes:
        raise ProtocolError("message", f"{len(payload)} bytes exceed the limit of {max_bytes}")
    try:
        top = msgpack.unpackb(
            payload,
            raw=False,
            use_list=True,
            object_pairs_hook=_pairs_hook,
            strict_map_key=False,
        )
    except msgpack.ExtraData as e:
        raise ProtocolError("message", f"{len(e.extra)} trailing bytes after the message") from None
    except (ValueError, msgpack.UnpackException) as e:
        if "Unpack failed: incomplete input" in str(e) or isinstance(e, msgpack.OutOfData):
            raise ProtocolError("message", f"truncated ({len(payload)} bytes)") from None
        raise ProtocolError("message", f"not msgpack: {e}") from None
    fields = _as_map(top, "message")
    if "proto" not in fields:
        raise ProtocolError("proto", "missing")
    version = _integer(fields["proto"], "proto")
    if version != PROTOCOL_VERSION:
        raise ProtocolError("proto", f"version {version} is not supported (this peer speaks {PROTOCOL_VERSION})")
    for key in fields:
        if key not in _ENVELOPE:
            raise ProtocolError(key, "unknown field")
    for key in ("type", "seq", "sender", "time", "data"):
        if key not in fields:
            raise ProtocolError(key, "missing")
    kind = fields["type"]
    if not isinstance(kind, str):
        raise ProtocolError("type", "expected a string")
    if kind not in TYPES:
        raise ProtocolError("type", f"unknown message type '{kind[:40]}'")
    seq = _integer(fields["seq"], "seq")
    if seq < 0:
        raise ProtocolError("seq", "must not be negative")
    if not isinstance(fields["sender"], str):
        raise ProtocolError("sender", "expected a string")
    parts = _as_map(fields["time"], "time")
    time_values = {}
    for name in _TIME:
        if name not in parts:
            raise ProtocolError(f"time.{name}", "missing")
        time_values[name] = _integer(parts.pop(name), f"time.{name}")
        if time_values[name] < 0:
            raise ProtocolError(f"time.{name}", "must not be negative")
    if parts:
        raise ProtocolError(f"time.{next(iter(parts))}", "unknown field")
    data = {k: _data_value(v, _join("data", k), 2, max_depth) for k, v in _as_map(fields["data"], "data").items()}
    return Message(kind, seq, fields["sender"], Time(**time_values), data)


def require(data: dict[str, Any], name: str, shape: tuple[int, ...] | None = None, kind: type | None = None) -> Any:
    """`data[name]` of a received message, or a ProtocolError naming `data.NAME` when it is missing, is not a float
    array of `shape` (when given) or not of `kind` (when given; an int passes for a float), like the C++ Reader."""
    path = f"data.{name}"
    if name not in data:
        raise ProtocolError(path, "missing")
    value = data[name]
    if shape is not None:
        if not isinstance(value, np.ndarray):
            raise ProtocolError(path, "expected a float array")
        if tuple(value.shape) != tuple(shape):
            raise ProtocolError(path, f"shape {list(value.shape)}: expected {list(shape)}")
    if kind is not None:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) if kind is float else isinstance(value, kind)
        if not ok:
            raise ProtocolError(path, f"expected {kind.__name__}")
    return value
