"""Small message factories for the deploy tests (valid messages of every stream)."""

from __future__ import annotations

import numpy as np

from common.messages import (
    AudioChunk,
    CameraFrame,
    Label,
    MotionCommand,
    SpeechAct,
    Trajectory,
    Utterance,
)


def utterance(i: int, robot: str = "pepper1") -> Utterance:
    return Utterance(
        robot=robot,
        utterance_id=f"{robot}-u{i:04d}",
        seq=i,
        text=f"test sentence number {i}",
        t0=float(i),
        t1=float(i) + 0.5,
        confidence=0.9,
    )


def label(uid: str, robot: str = "pepper1") -> Label:
    return Label(
        robot=robot,
        utterance_id=uid,
        label=SpeechAct.NEITHER,
        confidence=0.8,
        backend="test",
        latency_ms=1.0,
        t0=0.0,
        t1=0.5,
    )


def trajectory(uid: str, source: str = "mimic", robot: str = "pepper1") -> Trajectory:
    return Trajectory(
        robot=robot, utterance_id=uid, source=source, times=np.array([0.0, 0.5]), angles=np.zeros((2, 12))
    )


def speech_like(seconds: float, sample_rate: int = 16000, seed: int = 0) -> np.ndarray:
    """int16 audio with a voice's rhythm: a gliding 120-160 Hz tone with noise, in
    syllables about 4 per second (what sgen's beat finder reacts to)."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(seconds * sample_rate)) / sample_rate
    env = np.clip(np.sin(2 * np.pi * 4.0 * t + rng.uniform(0, 2 * np.pi)), 0, None) ** 2
    f0 = 140.0 + 20.0 * np.sin(2 * np.pi * 0.5 * t)
    voiced = np.sin(2 * np.pi * np.cumsum(f0) / sample_rate) + 0.3 * rng.standard_normal(t.size)
    return (env * voiced * 8000).astype(np.int16)


def spoken(i: int, text: str, seconds: float, robot: str = "pepper1") -> Utterance:
    """Utterance number i of ``robot`` with ``seconds`` of speech-like audio, stamped now."""
    t0 = float(i) * 100.0
    return Utterance(
        robot=robot,
        utterance_id=f"{robot}-u{i:04d}",
        seq=i,
        text=text,
        t0=t0,
        t1=t0 + seconds,
        confidence=0.9,
        audio=speech_like(seconds, seed=i),
    )


def hold(uid: str, pose, seconds: float, robot: str = "pepper1") -> Trajectory:
    """A mimic trajectory that holds ``pose`` for ``seconds`` (the arbiter blends into it)."""
    q = np.asarray(pose, float)
    return Trajectory(
        robot=robot, utterance_id=uid, source="mimic", times=np.array([0.0, seconds]), angles=np.stack([q, q])
    )


def command(cmd: str = "activate", robot: str = "pepper1") -> MotionCommand:
    return MotionCommand(robot=robot, command=cmd, reason="test")


def audio(seq: int, robot: str = "pepper1") -> AudioChunk:
    return AudioChunk(robot=robot, seq=seq, t0=float(seq), sample_rate=16000, samples=np.zeros(160, np.int16))


def frame(seq: int, robot: str = "pepper1") -> CameraFrame:
    return CameraFrame(robot=robot, seq=seq, t=float(seq), image=np.zeros((8, 8, 3), np.uint8))


def np_full(shape, value) -> np.ndarray:
    return np.full(shape, value)
