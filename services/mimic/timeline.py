"""Which camera frames belong to the stream's timeline, judged by their own times.

A frame's ``t`` is the capture host's clock (the robot's), not this host's, so it is
never compared with the local clock. A frame is taken when it comes after the latest
taken frame by at most ``max_jump_s``; others are rejected and counted. One stray
stamp (t = 1e12, or a frame from the past) is thus rejected alone and the stream goes
on. When the camera's clock really changes (a bridge restarted, the robot's clock
stepped, or the very first frame was the stray one), the rejected frames agree with
one another: after ``reanchor_frames`` of them in a row, each after the previous by at
most ``max_jump_s``, the gate re-anchors on them and says so, and the caller starts a
new buffer when the new timeline lies before the old one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Verdict = Literal["take", "reanchor"]


class FrameOutOfLine(ValueError):
    """A frame whose time does not fit the stream (the message says how)."""


@dataclass
class FrameTimeline:
    max_jump_s: float = 10.0
    reanchor_frames: int = 15
    latest: float | None = None  #: time of the latest frame taken
    rejected: int = 0
    reanchored: int = 0
    _run: int = 0  #: rejected frames in a row that agree with one another
    _run_latest: float | None = None

    def check(self, t: float) -> Verdict:
        """``take`` or ``reanchor`` (take it, the timeline moved to it); raises FrameOutOfLine."""
        if self.latest is None or 0.0 < t - self.latest <= self.max_jump_s:
            self.latest, self._run, self._run_latest = t, 0, None
            return "take"
        prev = self._run_latest
        self._run = self._run + 1 if prev is not None and 0.0 < t - prev <= self.max_jump_s else 1
        self._run_latest = t
        if self._run >= self.reanchor_frames:
            self.latest, self._run, self._run_latest = t, 0, None
            self.reanchored += 1
            return "reanchor"
        self.rejected += 1
        gap = t - self.latest
        how = "not after" if gap <= 0 else f"{gap:.3g} s after"
        raise FrameOutOfLine(
            f"frame t={t:.3f} is {how} the latest frame t={self.latest:.3f} (more than {self.max_jump_s:g} s "
            f"jumps are rejected; {self.reanchor_frames} agreeing frames in a row start a new timeline)"
        )
