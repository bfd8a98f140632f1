"""The arbiter's bookkeeping types: what waits, what plays, what a tick returns."""

from __future__ import annotations

from collections import OrderedDict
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
    heard: float  #: when the arbiter first heard of its sentence (monotonic): lateness counts from here
    note: str = ""  #: what the trajectory says it is when not what was asked (mimic with no person seen)

    def stale(self, now: float, max_lateness_s: float) -> str | None:
        """The drop reason if this gesture would start more than ``max_lateness_s``
        after its sentence was heard (0: never stale), else None."""
        late = now - self.heard
        if max_lateness_s <= 0 or late <= max_lateness_s:
            return None
        return f"stale: would start {late:.1f} s after its sentence was heard (max_lateness_s {max_lateness_s:g})"


class Heard:
    """When this arbiter first heard each utterance (its Utterance, or else the first
    label or trajectory about it), on its own monotonic clock: no capture clock and no
    recorded stamp enters, so neither a replay nor clock skew makes a gesture look late.
    The one exception is history the bus delivered past its window (common.bus
    ``on_expired``): it counts from when it was published. Bounded: the most recent
    ``size`` utterances."""

    def __init__(self, size: int = 4096):
        self.size = size
        self._t: OrderedDict[str, float] = OrderedDict()

    def note(self, uid: str, now: float) -> bool:
        """Remember when ``uid`` was first heard; True if that is new (first news, or
        news of an earlier time)."""
        if uid in self._t and self._t[uid] <= now:
            return False
        self._t[uid] = now
        while len(self._t) > self.size:
            self._t.popitem(last=False)
        return True

    def first(self, uid: str, default: float) -> float:
        """When ``uid`` was first heard: noted here, or ``default`` if that is earlier."""
        return min(self._t.get(uid, default), default)

    def forget(self, uid: str) -> None:
        self._t.pop(uid, None)


@dataclass
class Playing:
    job: Job | None  #: None for internal moves (to rest / safe pose)
    plan: SafeTrajectory
    t0: float  #: monotonic start
    t_start_wall: float
    sent_t: list[float] = field(default_factory=list)
    sent_q: list[np.ndarray] = field(default_factory=list)
    speech: dict[str, float] | None = None  #: speech_start, gesture_start, speech_offset_ms (services.motion.speech)

    def result(
        self, robot: str, status: str, reason: str, now: float, overlap: str
    ) -> tuple[Trajectory | None, Outcome]:
        """How this gesture ended: the angles actually sent (None if nothing was) and its Outcome."""
        job = self.job
        assert job is not None
        lab = job.label
        sent = None
        if self.sent_t:
            t = np.array(self.sent_t)
            keep = np.concatenate([[True], np.diff(t) > 0])
            info = {
                "t_start": self.t_start_wall,
                "status": status,
                "reason": reason,
                "label": lab.label.value,
                "safety": self.plan.report,
                "overlap": overlap,
            }
            sent = Trajectory(
                robot=robot,
                utterance_id=lab.utterance_id,
                source=job.source,
                times=t[keep] - t[0],
                angles=np.array(self.sent_q)[keep],
                info=info,
            )
        if status == "executed" and job.note and not reason:
            reason = job.note  # e.g. mimic held the neutral pose: nobody was in the camera's view
        lat = (self.t_start_wall - lab.utterance_stamp) * 1000.0 if lab.utterance_stamp > 0 else None
        return sent, Outcome(
            robot=robot,
            utterance_id=lab.utterance_id,
            status=status,
            reason=reason,
            label=lab.label,
            source=job.source,
            latency_ms=lat,
            duration_s=max(0.0, now - self.t0),
            **(self.speech or {}),
        )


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
