import math

import msgpack
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from common.codec import DecodeError, decode, encode
from common.messages import (
    AudioChunk,
    CameraFrame,
    Label,
    MotionState,
    Outcome,
    SpeechAct,
    Trajectory,
    Utterance,
)


def traj(n=3, **kw):
    return Trajectory(
        robot="pepper1", utterance_id="u1", source="mimic", times=np.arange(n) * 0.1, angles=np.zeros((n, 12)), **kw
    )


def test_arrays_travel_as_typed_binary_not_lists():
    t = traj(100)
    payload = encode(t)
    body = msgpack.unpackb(payload, raw=False, ext_hook=lambda code, data: ("ext", code, len(data)))
    assert body["angles"][0] == "ext" and body["angles"][1] == 1
    back = decode(payload, Trajectory)
    assert back.angles.dtype == np.float64 and back.angles.shape == (100, 12)
    np.testing.assert_array_equal(back.times, t.times)


def test_every_message_round_trips():
    msgs = [
        AudioChunk(robot="r1", seq=0, t0=1.0, sample_rate=16000, samples=np.arange(160, dtype=np.int16)),
        CameraFrame(robot="r1", seq=2, t=3.0, image=np.zeros((8, 9, 3), np.uint8)),
        Utterance(
            robot="r1", utterance_id="u", seq=0, text="hello", t0=1, t1=2, confidence=0.5, audio=np.ones(10, np.int16)
        ),
        Label(
            robot="r1",
            utterance_id="u",
            label=SpeechAct.INSTRUCTION,
            confidence=0.9,
            backend="embedded",
            latency_ms=2.0,
            t0=1,
            t1=2,
        ),
        traj(),
        MotionState(
            robot="r1",
            active=True,
            estop=False,
            backend="pybullet",
            pose=np.zeros(12),
            last_outcomes=[Outcome(robot="r1", utterance_id="u", status="executed")],
        ),
    ]
    for m in msgs:
        back = decode(encode(m), type(m))
        assert type(back) is type(m)
        for name in type(m).model_fields:
            a, b = getattr(m, name), getattr(back, name)
            if isinstance(a, np.ndarray):
                np.testing.assert_array_equal(a, b)
                assert a.dtype == b.dtype
            elif name != "last_outcomes":
                assert a == b, name
    assert decode(encode(msgs[-1])).last_outcomes[0].utterance_id == "u"


@pytest.mark.parametrize(
    "payload,reason",
    [
        (b"", "undecodable"),
        (b"\xc1", "undecodable"),
        (msgpack.packb([1, 2]), "expected a map"),
        (msgpack.packb({"_type": "Nope"}), "unknown message type"),
        (msgpack.packb({"_type": "Label", "robot": "r"}), "invalid Label"),
    ],
)
def test_malformed_payloads_say_why(payload, reason):
    with pytest.raises(DecodeError, match=reason):
        decode(payload)


def _with(msg, **fields):
    body = msgpack.unpackb(encode(msg), raw=False, ext_hook=lambda c, d: msgpack.ExtType(c, d))
    body.update(fields)
    return msgpack.packb(body, use_bin_type=True)


def test_unknown_schema_version_nan_and_wrong_shape_are_rejected():
    with pytest.raises(DecodeError, match="schema version"):
        decode(_with(traj(), schema_version=99), Trajectory)
    bad = traj()
    nan = encode(bad).replace(np.zeros(1).tobytes() * 1, np.array([math.nan]).tobytes(), 1)
    with pytest.raises(DecodeError, match="NaN"):
        decode(nan, Trajectory)
    with pytest.raises(DecodeError):
        decode(_with(traj(), angles=msgpack.ExtType(1, msgpack.packb(["<f8", [3, 11]]) + bytes(3 * 11 * 8))))
    with pytest.raises(DecodeError, match="bytes"):
        decode(_with(traj(), angles=msgpack.ExtType(1, msgpack.packb(["<f8", [3, 12]]) + bytes(5))))
    with pytest.raises(DecodeError, match="expected Trajectory"):
        decode(encode(Outcome(robot="r", utterance_id="u", status="dropped")), Trajectory)


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=400))
def test_random_bytes_never_escape_as_other_exceptions(data):
    try:
        decode(data)
    except DecodeError:
        pass


def _encoded(cls, **fields) -> bytes:
    """A payload of ``cls`` with ``fields`` as given, past the constructor's checks."""
    return encode(cls.model_construct(schema_version=1, robot="pepper1", stamp=1.0, **fields))


@pytest.mark.parametrize(
    "cls, fields, reason",
    [
        (AudioChunk, dict(seq=0, t0=0.0, sample_rate=1, samples=np.zeros(8, np.int16), source="mic"), "sample_rate"),
        (AudioChunk, dict(seq=0, t0=math.inf, sample_rate=16000, samples=np.zeros(8, np.int16), source="mic"), "t0"),
        (
            AudioChunk,
            dict(seq=0, t0=0.0, sample_rate=8000, samples=np.zeros(8000 * 11, np.int16), source="mic"),
            "10 s",
        ),
        (CameraFrame, dict(seq=0, t=math.nan, image=np.zeros((8, 8, 3), np.uint8), source="camera"), "finite"),
        (
            Utterance,
            dict(
                utterance_id="u",
                seq=0,
                text="hi",
                t0=0.0,
                t1=3e4,
                language="en",
                confidence=1.0,
                sample_rate=16000,
                audio=np.zeros(0, np.int16),
                model="",
            ),
            "utterance may last",
        ),
        (
            Label,
            dict(
                utterance_id="u",
                label=SpeechAct.NEITHER,
                confidence=1.0,
                backend="b",
                model="",
                latency_ms=0.0,
                t0=0.0,
                t1=math.inf,
                text="",
                utterance_stamp=0.0,
                reason="",
            ),
            "finite",
        ),
        (
            Trajectory,
            dict(
                utterance_id="u",
                source="sgen",
                times=np.arange(20_000) * 0.005,
                angles=np.zeros((20_000, 12)),
                joint_names=traj().joint_names,
                info={},
            ),
            "at most",
        ),
        (
            Trajectory,
            dict(
                utterance_id="u",
                source="sgen",
                times=np.array([0.0, 1e5]),
                angles=np.zeros((2, 12)),
                joint_names=traj().joint_names,
                info={},
            ),
            "must lie in",
        ),
    ],
)
def test_absurd_but_well_formed_messages_are_rejected_at_decode(cls, fields, reason):
    with pytest.raises(DecodeError, match=reason):
        decode(_encoded(cls, **fields), cls)
