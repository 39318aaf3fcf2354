"""Writes the committed byte-level test vectors (run from the repository root:
`.venv/bin/python protocol/vectors/generate.py`). Both the C++ and the Python tests
read these files: valid vectors must decode and re-encode to the same bytes in each
language, invalid ones must be rejected with the field named in invalid/expected.txt.
"""

from pathlib import Path

import msgpack
import numpy as np

from mpsfem_protocol import Message, Time, encode

HERE = Path(__file__).parent


def valid_messages() -> dict[str, Message]:
    points = {
        "area": np.array([0.01, 0.01, 0.0]),
        "body": [0, 0, 0],
        "normal": np.array([[0.0, -1.0], [0.0, -1.0], [0.0, 0.0]]),
        "position": np.array([[3.5, 1.095], [3.51, 1.095], [3.505, 1.1]]),
    }
    nodes = {"body": [0, 0], "position": np.array([[3.5, 1.11], [4.5, 1.11]])}
    state = np.array([[0.0, 1.5e-3, -2.0e-4], [1.0e-6, -3.25e-3, 4.0e-4]])
    return {
        "hello_fluid": Message("HELLO", 0, "fluid", Time(), {"bodies": ["plate"], "points": points, "role": "fluid", "solver": "mps"}),
        "hello_structure": Message(
            "HELLO", 0, "structure", Time(),
            {"bodies": ["plate"], "dofs": ["u", "v", "theta"], "nodes": nodes, "role": "structure", "solver": "fem-beam"},
        ),
        "config": Message("CONFIG", 1, "coupler", Time(), {"dt": 0.001, "dt_ticks": 1000000, "end_ticks": 30000000000, "substeps": 5}),
        "advance_fluid": Message(
            "ADVANCE", 17, "coupler", Time(window=3, substep=2, iter=0, tick=1400000),
            {"position": points["position"] + 1e-4, "velocity": np.array([[0.0, 0.1], [0.0, 0.1], [-0.0, 0.1]])},
        ),
        "result_fluid": Message("RESULT", 9, "fluid", Time(3, 2, 0, 1400000), {"pressure": np.array([1234.5, -12.25, 0.0])}),
        "advance_structure": Message("ADVANCE", 18, "coupler", Time(4, 0, 0, 2000000), {"force": state * 1e3}),
        "result_structure": Message(
            "RESULT", 4, "structure", Time(4, 0, 0, 2000000),
            {"acceleration": state * 7.0, "displacement": state, "velocity": state * -2.0},
        ),
        "heartbeat": Message("HEARTBEAT", 4294967296, "structure", Time()),
        "abort": Message("ABORT", 2, "coupler", Time(), {"reason": "fluid: silent for 3.0 s (killed or stopped) \u00e9"}),
        "bye": Message("BYE", 300, "coupler", Time(window=100, tick=100000000)),
        "scalars": Message(
            "CONFIG", 127, "coupler", Time(1, 2, 3, 2**40),
            {"big": 2**62, "empty": np.zeros((0, 2)), "false": False, "neg": -33, "nil": None, "pi": 3.141592653589793,
             "tiny": 1e-300, "list": [1, "two", 3.0, [True]], "nested": {"b": 1, "a": {"z": "y"}}},
        ),
    }


def raw(obj) -> bytes:
    return msgpack.packb(obj, use_bin_type=True)


def envelope(**overrides):
    base = {"data": {}, "proto": 1, "sender": "fluid", "seq": 0,
            "time": {"iter": 0, "substep": 0, "tick": 0, "window": 0}, "type": "HEARTBEAT"}
    base.update(overrides)
    return base


def duplicate_key_message() -> bytes:
    packer = msgpack.Packer(use_bin_type=True)
    out = packer.pack_map_header(6)
    for key, value in envelope().items():
        out += packer.pack(key)
        if key == "data":
            out += packer.pack_map_header(2) + packer.pack("area") + packer.pack(1) + packer.pack("area") + packer.pack(2)
        else:
            out += packer.pack(value)
    return out


def invalid_messages(valid: dict[str, bytes]) -> dict[str, tuple[bytes, str]]:
    hello = valid["hello_fluid"]
    position_bad_shape = {"f64le": np.zeros(6).tobytes(), "shape": [3, 3]}
    return {
        "truncated": (hello[:-5], "message"),
        "trailing_bytes": (hello + b"\x00", "message"),
        "not_a_map": (raw([1, 2, 3]), "message"),
        "empty": (b"", "message"),
        "huge_map_claim": (b"\xdf\xff\xff\xff\xff" + raw("data"), "message"),
        "version_2": (raw(envelope(proto=2)), "proto"),
        "missing_proto": (raw({k: v for k, v in envelope().items() if k != "proto"}), "proto"),
        "unknown_type": (raw(envelope(type="JUMP")), "type"),
        "seq_as_string": (raw(envelope(seq="7")), "seq"),
        "missing_tick": (raw(envelope(time={"iter": 0, "substep": 0, "window": 0})), "time.tick"),
        "negative_window": (raw(envelope(time={"iter": 0, "substep": 0, "tick": 0, "window": -1})), "time.window"),
        "unknown_field": (raw(envelope(colour="red")), "colour"),
        "shape_mismatch": (raw(envelope(type="HELLO", data={"points": {"position": position_bad_shape}})), "data.points.position.f64le"),
        "negative_extent": (raw(envelope(data={"a": {"f64le": b"", "shape": [-1]}})), "data.a.shape[0]"),
        "bin_outside_array": (raw(envelope(data={"x": b"abc"})), "data.x"),
        "data_not_a_map": (raw(envelope(data=[1])), "data"),
        "duplicate_key": (duplicate_key_message(), "data.area"),
        "integer_too_large": (raw(envelope(seq=2**64 - 1)), "seq"),
    }


def main() -> None:
    valid = {name: encode(message) for name, message in valid_messages().items()}
    for name, payload in valid.items():
        (HERE / f"{name}.msgpack").write_bytes(payload)
    lines = []
    for name, (payload, field) in invalid_messages(valid).items():
        (HERE / "invalid" / f"{name}.msgpack").write_bytes(payload)
        lines.append(f"{name} {field}")
    (HERE / "invalid" / "expected.txt").write_text("# vector  field the decoder must name\n" + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
