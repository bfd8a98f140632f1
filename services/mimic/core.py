"""The mimic service's core, free of zenoh: frames in (pose -> mapping -> ring
buffer), labels in (trajectory of [t0, t1] out). The node only moves messages."""

from __future__ import annotations

import logging
import threading
import time
from typing import Any, Protocol

import numpy as np

from common.joints import clamp
from common.messages import CameraFrame, Label, SpeechAct, Trajectory
from services.mimic.buffer import Entry, PoseBuffer
from services.mimic.config import Settings
from services.mimic.keyframes import window_trajectory
from services.mimic.landmarks import PoseObs
from services.mimic.pipeline import Mimic, Step
from services.mimic.timeline import FrameOutOfLine, FrameTimeline

log = logging.getLogger(__name__)
MIMIC_LABELS = (SpeechAct.CONSENT, SpeechAct.INSTRUCTION)


class Estimator(Protocol):
    def process(self, rgb: np.ndarray) -> PoseObs | None: ...


class FrameRejected(ValueError):
    """A camera frame the core will not use (the node counts it)."""


class MimicCore:
    def __init__(self, settings: Settings, estimator: Estimator):
        self.settings = settings
        self.estimator = estimator
        self.neutral = settings.neutral_pose()
        self.mimic = self._new_mimic()
        self.buffer = PoseBuffer(span_s=settings.buffer_s)
        self.timeline = FrameTimeline(settings.frame_jump_s, settings.reanchor_frames)
        self._lock = threading.Lock()  # one frame at a time through estimator + tracker
        self.frames = 0
        self.frames_with_person = 0
        self.pose_s = 0.0

    def process_frame(self, frame: CameraFrame) -> Step:
        """Pose + mapping of one frame, stored in the buffer under frame.t."""
        with self._lock:
            try:
                verdict = self.timeline.check(frame.t)
            except FrameOutOfLine as exc:
                raise FrameRejected(str(exc)) from None
            if verdict == "reanchor":
                self._reanchor(frame.t)
            t_start = time.perf_counter()
            obs = self.estimator.process(frame.image)
            step = self.mimic.step(frame.t, obs)
            self.pose_s += time.perf_counter() - t_start
            self.frames += 1
            self.frames_with_person += int(step.person)
            self.buffer.append(Entry(frame.t, step.angles, step.person, step.seen))
            return step

    def _new_mimic(self) -> Mimic:
        s = self.settings
        return Mimic(s.method, self.neutral, s.map_options(), s.track_options())

    def _reanchor(self, t: float) -> None:
        """The camera's frames agree on a new timeline: follow it with fresh filters (and a
        fresh buffer when it lies before the frames buffered)."""
        latest = self.buffer.latest_t
        log.warning("camera timeline moved from t=%s to t=%.3f: following it", latest, t)
        self.mimic = self._new_mimic()
        if latest is not None and t <= latest:
            self.buffer.clear()

    def trajectory_for(self, label: Label, wait_s: float | None = None) -> Trajectory | None:
        """The trajectory of [t0, t1] for a CONSENT/INSTRUCTION label (None for others).
        Waits (bounded) for frames up to t1, then uses what the buffer has."""
        if label.label not in MIMIC_LABELS:
            return None
        s = self.settings
        t_wait = time.perf_counter()
        wait = s.wait_for_frames_s if wait_s is None else wait_s
        latest = self.buffer.latest_t
        if self.buffer.stalled(wait):  # the camera has stopped: waiting would only delay
            wait = 0.0
        elif latest is not None and label.t1 - s.frame_slack_s - latest > wait:
            wait = 0.0  # frame times advance at most 1 s a second: t1 cannot be reached in time
        complete = self.buffer.wait_until(label.t1 - s.frame_slack_s, wait)
        waited_ms = (time.perf_counter() - t_wait) * 1000
        win = self.buffer.window(label.t0, label.t1)
        times, angles, info = window_trajectory(
            win.times, win.angles, win.person, label.t0, label.t1, s.keyframe_every, self.neutral
        )
        info.update(
            {
                "method": s.method,
                "complete": complete,
                "wait_ms": round(waited_ms, 1),
                "window_s": round(label.t1 - label.t0, 3),
            }
        )
        if info["frames_with_person"] == 0:
            info["reason"] = "no frames in the window" if info["frames"] == 0 else "no person in the window"
        return Trajectory(
            robot=label.robot,
            utterance_id=label.utterance_id,
            source="mimic",
            times=times,
            angles=clamp(angles),
            info=info,
        )

    def stats(self) -> dict[str, Any]:
        fps = self.frames / self.pose_s if self.pose_s > 0 else 0.0
        return {
            "method": self.settings.method,
            "frames": self.frames,
            "frames_with_person": self.frames_with_person,
            "pose_fps": round(fps, 1),
            "buffer_frames": len(self.buffer),
            "buffer_latest_t": self.buffer.latest_t,
            "frames_out_of_line": self.timeline.rejected,
            "timeline_reanchored": self.timeline.reanchored,
        }
