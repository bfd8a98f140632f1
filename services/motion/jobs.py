"""The arbiter's bookkeeping types: what waits, what plays, what a tick returns."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from common.messages import Label, Outcome, SpeechAct, Trajectory
from services.motion.safety import SafeTrajectory

Source = Literal["mimic", "sgen", "rest"]


@dataclass
class Job:
    label: Label
    source: Source
    times: np.ndarray
    angles: np.ndarray
    received: float


@dataclass
class Playing:
    job: Job | None  #: None for internal moves (to rest / safe pose)
    plan: SafeTrajectory
    t0: float  #: monotonic start
    t_start_wall: float
    sent_t: list[float] = field(default_factory=list)
    sent_q: list[np.ndarray] = field(default_factory=list)


@dataclass
class Pending:
    label: Label | None = None
    label_time: float = 0.0
    trajs: dict[str, tuple[Trajectory, float]] = field(default_factory=dict)
    first_seen: float = 0.0


@dataclass
class TickOut:
    command: np.ndarray | None = None  #: positions to send now (None: send nothing)
    stiffness: bool | None = None  #: change of stiffness to apply, if any
    outcomes: list[Outcome] = field(default_factory=list)
    sent: list[Trajectory] = field(default_factory=list)
    changed: bool = False


def wanted_source(label: SpeechAct, unknown_policy: str) -> Source:
    if label in (SpeechAct.CONSENT, SpeechAct.INSTRUCTION):
        return "mimic"
    if label == SpeechAct.NEITHER:
        return "sgen"
    return "sgen" if unknown_policy == "sgen" else "rest"
