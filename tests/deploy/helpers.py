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
    return Utterance(robot=robot, utterance_id=f"{robot}-u{i:04d}", seq=i, text=f"test sentence number {i}",
                     t0=float(i), t1=float(i) + 0.5, confidence=0.9)


def label(uid: str, robot: str = "pepper1") -> Label:
    return Label(robot=robot, utterance_id=uid, label=SpeechAct.NEITHER, confidence=0.8, backend="test",
                 latency_ms=1.0, t0=0.0, t1=0.5)


def trajectory(uid: str, source: str = "mimic", robot: str = "pepper1") -> Trajectory:
    return Trajectory(robot=robot, utterance_id=uid, source=source, times=np.array([0.0, 0.5]),
                      angles=np.zeros((2, 12)))


def command(cmd: str = "activate", robot: str = "pepper1") -> MotionCommand:
    return MotionCommand(robot=robot, command=cmd, reason="test")


def audio(seq: int, robot: str = "pepper1") -> AudioChunk:
    return AudioChunk(robot=robot, seq=seq, t0=float(seq), sample_rate=16000, samples=np.zeros(160, np.int16))


def frame(seq: int, robot: str = "pepper1") -> CameraFrame:
    return CameraFrame(robot=robot, seq=seq, t=float(seq), image=np.zeros((8, 8, 3), np.uint8))


def np_full(shape, value) -> np.ndarray:
    return np.full(shape, value)
