"""Shared builders for the motion tests."""

from __future__ import annotations

import time
from contextlib import contextmanager
from typing import Any

import numpy as np

from common.joints import REST_POSE
from common.messages import Label, SpeechAct, Trajectory, Utterance


def gesture(duration: float = 1.0, n: int = 26, amp: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    """A slow in-limit gesture starting and ending at rest with zero velocity."""
    t = np.linspace(0.0, duration, n)
    s = (1 - np.cos(2 * np.pi * t / duration)) / 2
    delta = np.array([0.2, 0.1, -amp, amp / 2, 0.3, -amp / 2, -amp, -amp / 2, -0.3, amp / 2, 0.0, 0.0])
    return t, REST_POSE + np.outer(s, delta)


def label(uid: str, act: str = "CONSENT", stamp: float | None = None, robot: str = "pepper1") -> Label:
    return Label(
        robot=robot,
        utterance_id=uid,
        label=SpeechAct(act),
        confidence=0.9,
        backend="test",
        latency_ms=1.0,
        t0=0.0,
        t1=1.0,
        utterance_stamp=time.time() if stamp is None else stamp,
    )


def utterance(uid: str, seq: int = 0, robot: str = "pepper1") -> Utterance:
    return Utterance(
        robot=robot, utterance_id=uid, seq=seq, text="a sentence of our own", t0=0.0, t1=1.0, confidence=0.9
    )


def traj(uid: str, source: str = "mimic", duration: float = 1.0, robot: str = "pepper1") -> Trajectory:
    t, a = gesture(duration)
    return Trajectory(robot=robot, utterance_id=uid, source=source, times=t, angles=a)


@contextmanager
def playing(backend, uid: str | None, duration: float = 3.0, **controller: Any):
    """A running controller on ``backend`` (``controller``: its keyword settings, reconnect
    every 0.1 s unless given), playing a ``duration`` s gesture for ``uid`` unless None:
    yields (engine, controller, outputs, stop event); stops it and joins its threads on exit."""
    import threading

    from services.motion.controller import Controller
    from services.motion.engine import Engine, EngineConfig

    outs: list = []
    e = Engine(EngineConfig(), active=True)
    ctl = Controller(e, backend, outs.append, **{"reconnect_s": 0.1, **controller})
    stop = threading.Event()
    threads = ctl.start(stop)
    try:
        if uid is not None:
            ctl.on_label(label(uid))
            ctl.on_trajectory(traj(uid, duration=duration))
        yield e, ctl, outs, stop
    finally:
        stop.set()
        for t in threads:
            t.join(2)
