"""Builders of the messages the console reads."""

from __future__ import annotations

import time

import numpy as np

from common.joints import REST_POSE
from common.messages import Label, MotionState, Outcome, SpeechAct, Utterance


def utterance(uid: str, text: str = "Take a deep breath in for me", seq: int = 0, robot: str = "pepper1") -> Utterance:
    return Utterance(robot=robot, utterance_id=uid, seq=seq, text=text, t0=0.0, t1=1.0, confidence=0.9)


def label(uid: str, act: str = "INSTRUCTION", robot: str = "pepper1", conf: float = 0.91) -> Label:
    return Label(
        robot=robot,
        utterance_id=uid,
        label=SpeechAct(act),
        confidence=conf,
        backend="embedded",
        latency_ms=8.0,
        t0=0.0,
        t1=1.0,
        utterance_stamp=time.time(),
    )


def outcome(uid: str, status: str = "executed", source: str = "mimic", reason: str = "", robot: str = "pepper1"):
    return Outcome(robot=robot, utterance_id=uid, status=status, source=source, reason=reason, latency_ms=120.0)


def state(active: bool = True, estop: bool = False, pose=None, robot: str = "pepper1", **counters: int) -> MotionState:
    return MotionState(
        robot=robot,
        active=active,
        estop=estop,
        backend="record",
        pose=np.array(REST_POSE if pose is None else pose, dtype=float),
        counters=counters,
    )
