"""Python side of the byte-level contract: the committed vectors in protocol/vectors/
decode and re-encode to the same bytes, and the invalid ones are rejected naming
the same field the C++ decoder names (protocol/tests/test_vectors.cpp)."""

from pathlib import Path

import numpy as np
import pytest

from mpsfem_protocol import Message, ProtocolError, Time, decode, encode

VECTORS = Path(__file__).resolve().parents[1] / "vectors"
VALID = sorted(VECTORS.glob("*.msgpack"))
INVALID = [line.split() for line in (VECTORS / "invalid" / "expected.txt").read_text().splitlines() if not line.startswith("#")]


def test_there_are_vectors():
    assert len(VALID) >= 10 and len(INVALID) >= 15


@pytest.mark.parametrize("path", VALID, ids=lambda p: p.stem)
def test_valid_vector_round_trips_to_the_same_bytes(path):
    payload = path.read_bytes()
    assert encode(decode(payload)) == payload


@pytest.mark.parametrize("name,field", INVALID)
def test_invalid_vector_is_rejected_naming_the_field(name, field):
    with pytest.raises(ProtocolError) as error:
        decode((VECTORS / "invalid" / f"{name}.msgpack").read_bytes())
    assert error.value.field == field, str(error.value)


def test_hello_vector_holds_what_was_encoded():
    message = decode((VECTORS / "hello_fluid.msgpack").read_bytes())
    assert message.type == "HELLO" and message.sender == "fluid" and message.time == Time()
    points = message.data["points"]
    np.testing.assert_array_equal(points["position"], [[3.5, 1.095], [3.51, 1.095], [3.505, 1.1]])
    assert points["position"].shape == (3, 2) and points["area"].shape == (3,)
    assert points["body"] == [0, 0, 0]


def test_map_keys_are_sorted_whatever_the_insertion_order():
    a = encode(Message("CONFIG", 1, "coupler", Time(), {"b": 1, "a": 2}))
    b = encode(Message("CONFIG", 1, "coupler", Time(), {"a": 2, "b": 1}))
    assert a == b


def test_arrays_keep_shape_and_exact_values():
    values = np.random.default_rng(1).normal(size=(7, 3))
    out = decode(encode(Message("RESULT", 0, "structure", Time(1, 0, 0, 5), {"displacement": values})))
    assert out.data["displacement"].shape == (7, 3)
    np.testing.assert_array_equal(out.data["displacement"], values)


def test_oversized_message_is_rejected_naming_the_limit():
    payload = (VECTORS / "hello_fluid.msgpack").read_bytes()
    with pytest.raises(ProtocolError) as error:
        decode(payload, max_bytes=len(payload) - 1)
    assert error.value.field == "message" and "exceed the limit" in str(error.value)


def test_require_names_the_field_it_rejects():
    from mpsfem_protocol import require

    data = {"force": np.zeros((4, 3)), "dt": 0.01, "name": "x"}
    assert require(data, "force", (4, 3)).shape == (4, 3)
    assert require(data, "dt", kind=float) == 0.01
    for args, message in (((data, "velocity"), "data.velocity: missing"),
                          ((data, "force", (5, 3)), "data.force: shape [4, 3]: expected [5, 3]"),
                          ((data, "name", (1,)), "data.name: expected a float array"),
                          ((data, "name"), None)):
        if message is None:
            assert require(*args) == "x"
            continue
        with pytest.raises(ProtocolError, match=message.replace("[", r"\[").replace("]", r"\]")):
            require(*args)
    with pytest.raises(ProtocolError, match="data.name: expected float"):
        require(data, "name", kind=float)
