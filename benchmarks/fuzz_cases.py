"""The inputs benchmarks/fuzz.py throws: malformed bytes, wrong fields, and absurd but
schema-valid messages, for each input stream of the chain. Deterministic for a seed."""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import msgpack
import numpy as np

from common import keys
from common.codec import _pack_default, encode
from common.joints import REST_POSE
from common.messages import (
    AudioChunk,
    CameraFrame,
    Label,
    Message,
    MotionCommand,
    SpeechAct,
    Trajectory,
    Utterance,
)

ROBOT = "pepper1"
T_NOW = 1_700_000_000.0  #: the capture clock of the fuzzed messages


@dataclass(frozen=True)
class Case:
    name: str
    stream: str  #: keys.* stream the payload goes to
    payload: bytes
    kind: str  #: "bytes" (not a message), "field" (an invalid message), "absurd" (valid, absurd)


def pack(body: Any) -> bytes:
    return msgpack.packb(body, default=_pack_default, use_bin_type=True)


def body(msg: Message) -> dict[str, Any]:
    return {"_type": msg.TYPE, **{k: getattr(msg, k) for k in type(msg).model_fields}}


def samples(seconds: float, rate: int = 16000, amp: int = 3000, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.integers(-amp, amp, int(seconds * rate), endpoint=True).astype(np.int16)


def image(h: int = 120, w: int = 160, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 255, (h, w, 3), dtype=np.uint8)


def gesture(n: int = 51, dt: float = 0.04, amp: float = 0.4) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(n) * dt
    s = (1 - np.cos(2 * np.pi * t / t[-1])) / 2
    delta = np.array([0.2, 0.1, -amp, amp / 2, 0.3, -amp / 2, -amp, -amp / 2, -0.3, amp / 2, 0.0, 0.0])
    return t, REST_POSE + np.outer(s, delta)


def valid(stream: str, uid: str = "fuzz-valid") -> Message:
    """One valid message of each input stream."""
    if stream == keys.AUDIO:
        return AudioChunk(robot=ROBOT, seq=0, t0=T_NOW, sample_rate=16000, samples=samples(0.1))
    if stream == keys.CAMERA:
        return CameraFrame(robot=ROBOT, seq=0, t=T_NOW, image=image())
    if stream == keys.UTTERANCE:
        a = samples(1.0)
        return Utterance(
            robot=ROBOT, utterance_id=uid, seq=0, text="Hello there.", t0=T_NOW, t1=T_NOW + 1, confidence=0.9, audio=a
        )
    if stream == keys.LABEL:
        return label(uid, SpeechAct.NEITHER)
    if stream in (keys.MIMIC_TRAJECTORY, keys.SGEN_TRAJECTORY):
        t, a = gesture()
        src = "mimic" if stream == keys.MIMIC_TRAJECTORY else "sgen"
        return Trajectory(robot=ROBOT, utterance_id=uid, source=src, times=t, angles=a)
    if stream == keys.MOTION_COMMAND:
        return MotionCommand(robot=ROBOT, command="activate")
    raise ValueError(stream)


def label(uid: str, act: SpeechAct, t0: float = T_NOW, t1: float = T_NOW + 1.0) -> Label:
    return Label(
        robot=ROBOT,
        utterance_id=uid,
        label=act,
        confidence=0.9,
        backend="fuzz",
        latency_ms=1.0,
        t0=t0,
        t1=t1,
        utterance_stamp=0.0,
    )


INPUTS = (
    keys.AUDIO,
    keys.CAMERA,
    keys.UTTERANCE,
    keys.LABEL,
    keys.MIMIC_TRAJECTORY,
    keys.SGEN_TRAJECTORY,
    keys.MOTION_COMMAND,
)


def _ext(header: Any, data: bytes, code: int = 1) -> bytes:
    return pack({"_type": "AudioChunk", "samples": msgpack.ExtType(code, pack(header) + data)})


def malformed_bytes(stream: str, rng: np.random.Generator) -> Iterator[Case]:
    good = encode(valid(stream))
    other = encode(valid(keys.LABEL if stream != keys.LABEL else keys.AUDIO))
    raw = {
        "empty": b"",
        "not-msgpack": b"\x00not msgpack",
        "random-64": rng.bytes(64),
        "random-64k": rng.bytes(65536),
        "truncated": good[: len(good) // 2],
        "int": pack(5),
        "list": pack([1, 2, 3]),
        "string": pack("CameraFrame"),
        "no-type": pack({k: v for k, v in body(valid(stream)).items() if k != "_type"}),
        "unknown-type": pack({**body(valid(stream)), "_type": "Bogus"}),
        "other-type": other,
        "nested-100k": b"\x91" * 100_000 + b"\xc0",
        "map-claims-4G": b"\xdf\xff\xff\xff\xff",
        "bin-claims-4G": b"\xc6\xff\xff\xff\xff",
        "ext-unknown-code": _ext(["<i2", [4]], b"\x00" * 8, code=7),
        "ext-bad-header": _ext("garbage", b""),
        "ext-size-mismatch": _ext(["<i2", [1000]], b"\x00" * 10),
        "ext-bad-dtype": _ext(["<c16", [2]], b"\x00" * 32),
        "ext-shape-2^40": _ext(["<f8", [2**40]], b"\x00" * 8),
        "ext-negative-shape": _ext(["<f8", [-1]], b""),
    }
    for name, payload in raw.items():
        yield Case(f"{stream}:{name}", stream, payload, "bytes")


def _bad_values(value: Any) -> list[tuple[str, Any]]:
    out: list[tuple[str, Any]] = [("none", None), ("dict", {"a": 1}), ("list", [[1], ["x"]])]
    if isinstance(value, bool):
        return out
    if isinstance(value, float):
        out += [("nan", math.nan), ("inf", math.inf), ("-inf", -math.inf), ("str", "1.0")]
    elif isinstance(value, int):
        out += [("-1", -1), ("2^64-1", 2**64 - 1), ("float", 0.5), ("str", "7")]
    elif isinstance(value, str):
        out += [("int", 3), ("1MB", "x" * 1_000_000), ("nul", "\x00\x01")]
    elif isinstance(value, np.ndarray):
        out += [
            ("nan", np.full(value.shape, np.nan) if value.dtype.kind == "f" else value.astype(np.float64) * np.nan),
            ("0-d", np.float64(1.0)),
            ("wrong-ndim", value.reshape(-1)[:1].reshape(1, 1, 1) if value.size else value),
            ("bool", value.astype(bool)),
        ]
    return out


def bad_fields(stream: str) -> Iterator[Case]:
    b = body(valid(stream))
    for field, value in b.items():
        if field == "_type":
            continue
        for tag, bad in _bad_values(value):
            yield Case(f"{stream}:{field}={tag}", stream, pack({**b, field: bad}), "field")
        yield Case(f"{stream}:{field}-missing", stream, pack({k: v for k, v in b.items() if k != field}), "field")
    yield Case(f"{stream}:extra-field", stream, pack({**b, "evil": 1}), "field")
    yield Case(f"{stream}:schema-v2", stream, pack({**b, "schema_version": 2}), "field")
    yield Case(f"{stream}:robot-other", stream, pack({**b, "robot": "pepper2"}), "field")
    yield Case(f"{stream}:robot-bad", stream, pack({**b, "robot": "pepper1/../x"}), "field")


def absurd() -> Iterator[Case]:
    """Schema-valid but absurd messages (each must be handled, never stall or crash)."""
    A, C, U, L = keys.AUDIO, keys.CAMERA, keys.UTTERANCE, keys.LABEL
    full = np.full(480_000, 32767, np.int16)
    msg: Message
    for name, msg in {
        "10s-48k-noise": AudioChunk(robot=ROBOT, seq=1, t0=T_NOW + 1, sample_rate=48000, samples=samples(10, 48000)),
        "10s-8k-noise": AudioChunk(robot=ROBOT, seq=2, t0=T_NOW + 12, sample_rate=8000, samples=samples(10, 8000)),
        "full-scale": AudioChunk(robot=ROBOT, seq=3, t0=T_NOW + 23, sample_rate=48000, samples=full),
        "t0-1e12": AudioChunk(robot=ROBOT, seq=4, t0=1e12, sample_rate=16000, samples=samples(0.1)),
        "t0-past": AudioChunk(robot=ROBOT, seq=5, t0=-1e9, sample_rate=16000, samples=samples(0.1)),
        "t0-back": AudioChunk(robot=ROBOT, seq=6, t0=T_NOW, sample_rate=16000, samples=samples(0.1)),
        "float-pm1": AudioChunk(
            robot=ROBOT, seq=7, t0=1e12 + 1, sample_rate=16000, samples=np.tile(np.array([1, -1], np.float32), 800)
        ),
        "one-sample": AudioChunk(robot=ROBOT, seq=8, t0=1e12 + 2, sample_rate=16000, samples=samples(1 / 16000)),
        "seq-2^62": AudioChunk(robot=ROBOT, seq=2**62, t0=1e12 + 3, sample_rate=16000, samples=samples(0.1)),
        "stamp-1e12": AudioChunk(robot=ROBOT, seq=9, t0=1e12 + 4, sample_rate=16000, samples=samples(0.1), stamp=1e12),
    }.items():
        yield Case(f"{A}:{name}", A, encode(msg), "absurd")
    for name, msg in {
        "t-1e12": CameraFrame(robot=ROBOT, seq=1, t=1e12, image=image()),
        "t-past": CameraFrame(robot=ROBOT, seq=2, t=-1e9, image=image()),
        "t-zero": CameraFrame(robot=ROBOT, seq=3, t=0.0, image=image()),
        "8x8": CameraFrame(robot=ROBOT, seq=4, t=T_NOW + 0.1, image=image(8, 8)),
        "1920x1920": CameraFrame(robot=ROBOT, seq=5, t=T_NOW + 0.2, image=image(1920, 1920)),
        "8x4000": CameraFrame(robot=ROBOT, seq=6, t=T_NOW + 0.3, image=image(8, 4000)),
        "stamp-1e12": CameraFrame(robot=ROBOT, seq=7, t=T_NOW + 0.4, image=image(), stamp=1e12),
    }.items():
        yield Case(f"{C}:{name}", C, encode(msg), "absurd")
    long_audio = samples(120.0)
    for name, msg in {
        "120s-4000-chars": Utterance(
            robot=ROBOT,
            utterance_id="fuzz-u-long",
            seq=1,
            text=("Please take a deep breath in for me. " * 120)[:4000],
            t0=T_NOW,
            t1=T_NOW + 120,
            confidence=1.0,
            audio=long_audio,
        ),
        "t-1e12": Utterance(
            robot=ROBOT, utterance_id="fuzz-u-future", seq=2, text="ok", t0=1e12, t1=1e12 + 1, confidence=0.0
        ),
        "control-chars": Utterance(
            robot=ROBOT, utterance_id="fuzz-u-ctl", seq=3, text="\u202e\x00\x1b[2J" * 100, t0=0, t1=1, confidence=1
        ),
        "48k-claimed": Utterance(
            robot=ROBOT,
            utterance_id="fuzz-u-48k",
            seq=4,
            text="Hello.",
            t0=T_NOW,
            t1=T_NOW + 120,
            sample_rate=48000,
            confidence=1,
            audio=samples(0.01),
        ),
        "id-128": Utterance(
            robot=ROBOT, utterance_id="x" * 128, seq=5, text="Hi.", t0=T_NOW, t1=T_NOW + 1, confidence=1
        ),
    }.items():
        yield Case(f"{U}:{name}", U, encode(msg), "absurd")
    for name, msg in {
        "consent-120s": label("fuzz-u-long", SpeechAct.CONSENT, T_NOW, T_NOW + 120),
        "instruction-1e12": label("fuzz-l-future", SpeechAct.INSTRUCTION, 1e12, 1e12 + 120),
        "neither-120s": label("fuzz-u-long", SpeechAct.NEITHER, T_NOW, T_NOW + 120),
        "unknown-orphan": label("fuzz-l-orphan", SpeechAct.UNKNOWN),
        "duplicate": label("fuzz-u-long", SpeechAct.NEITHER),
        "past": label("fuzz-l-past", SpeechAct.CONSENT, -1e9, -1e9 + 1),
    }.items():
        yield Case(f"{L}:{name}", L, encode(msg), "absurd")
    for i in range(40):  # a flood of labels nobody answers
        yield Case(f"{L}:flood-{i}", L, encode(label(f"fuzz-flood-{i}", SpeechAct.NEITHER)), "absurd")
    rng = np.random.default_rng(5)
    t6000 = np.linspace(0.0, 180.0, 6000)
    for stream, src in ((keys.MIMIC_TRAJECTORY, "mimic"), (keys.SGEN_TRAJECTORY, "sgen")):
        for name, (t, a) in {
            "6000-frames-1e6-rad": (t6000, rng.uniform(-1e6, 1e6, (6000, 12))),
            "6000-frames-jitter": (np.arange(6000) * 0.02, rng.uniform(-3, 3, (6000, 12))),
            "6000-frames-1e-9-apart": (np.arange(6000) * 1e-9, rng.uniform(-3, 3, (6000, 12))),
            "one-frame-far": (np.zeros(1), np.full((1, 12), 1e300)),
        }.items():
            uid = f"fuzz-{src}-{name}"
            yield Case(f"{L}:for-{src}-{name}", L, encode(label(uid, _act(src))), "absurd")
            traj = Trajectory(robot=ROBOT, utterance_id=uid, source=src, times=t, angles=a)
            yield Case(f"{stream}:{name}", stream, encode(traj), "absurd")
        deep: Any = "x"
        for _ in range(200):
            deep = {"d": deep}
        t, a = gesture()
        for name, traj in {
            "source-rest": Trajectory(robot=ROBOT, utterance_id="fuzz-src", source="rest", times=t, angles=a),
            "source-other": Trajectory(
                robot=ROBOT, utterance_id="fuzz-src2", source="sgen" if src == "mimic" else "mimic", times=t, angles=a
            ),
            "info-1MB": Trajectory(
                robot=ROBOT, utterance_id="fuzz-info", source=src, times=t, angles=a, info={"x": "y" * 1_000_000}
            ),
            "info-deep": Trajectory(
                robot=ROBOT, utterance_id="fuzz-deep", source=src, times=t, angles=a, info={"deep": deep}
            ),
        }.items():
            yield Case(f"{stream}:{name}", stream, encode(traj), "absurd")


def _act(src: str) -> SpeechAct:
    return SpeechAct.CONSENT if src == "mimic" else SpeechAct.NEITHER


def commands() -> Iterator[Case]:
    """Operator commands out of order, then the release + activate that restore service."""
    seq = ["estop"] * 10 + ["activate", "deactivate", "activate", "release", "release", "deactivate"]
    for i, c in enumerate(seq):
        msg = MotionCommand(robot=ROBOT, command=c, reason="f" * (10_000 if i == 0 else 1))
        yield Case(f"{keys.MOTION_COMMAND}:{c}-{i}", keys.MOTION_COMMAND, encode(msg), "absurd")


def all_cases(seed: int = 1) -> list[Case]:
    rng = np.random.default_rng(seed)
    out: list[Case] = []
    for stream in INPUTS:
        out += malformed_bytes(stream, rng)
        out += bad_fields(stream)
    out += absurd()
    order = rng.permutation(len(out))
    shuffled = [out[i] for i in order]
    return shuffled + list(commands())  # commands last: the arbiter is restored after them
