"""A time-indexed ring buffer of mapped poses (by frame time), safe across threads.

The pose worker appends frames in time order; a label handler cuts [t0, t1] out of
it, waiting (bounded) for the frames up to t1 when they have not arrived yet.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Entry:
    t: float
    angles: np.ndarray  #: (12,) output angles
    person: bool
    seen: int = 0  #: how many of the 12 joints were measured


@dataclass(frozen=True)
class Window:
    times: np.ndarray
    angles: np.ndarray  #: (n, 12)
    person: np.ndarray  #: (n,) bool

    def __len__(self) -> int:
        return len(self.times)


class PoseBuffer:
    def __init__(self, span_s: float = 60.0, max_frames: int = 10_000):
        self.span_s = span_s
        self._items: deque[Entry] = deque(maxlen=max_frames)
        self._cv = threading.Condition()
        self._last_append: float | None = None  #: monotonic time of the last append

    def __len__(self) -> int:
        with self._cv:
            return len(self._items)

    @property
    def latest_t(self) -> float | None:
        with self._cv:
            return self._items[-1].t if self._items else None

    @property
    def earliest_t(self) -> float | None:
        with self._cv:
            return self._items[0].t if self._items else None

    def append(self, entry: Entry) -> bool:
        """Add a frame; False (and nothing stored) if it is not after the latest one."""
        with self._cv:
            if self._items and entry.t <= self._items[-1].t:
                return False
            self._items.append(entry)
            self._last_append = time.monotonic()
            while self._items and self._items[0].t < entry.t - self.span_s:
                self._items.popleft()
            self._cv.notify_all()
            return True

    def clear(self) -> None:
        """Forget every frame (the camera's timeline started again, earlier)."""
        with self._cv:
            self._items.clear()

    def stalled(self, quiet_s: float) -> bool:
        """True when frames came before but none for ``quiet_s`` seconds (camera gone)."""
        with self._cv:
            return self._last_append is not None and time.monotonic() - self._last_append > quiet_s

    def wait_until(self, t: float, timeout: float) -> bool:
        """Block until a frame at or after ``t`` is stored (True) or ``timeout`` s pass."""
        with self._cv:
            return self._cv.wait_for(lambda: bool(self._items) and self._items[-1].t >= t, timeout)

    def window(self, t0: float, t1: float) -> Window:
        with self._cv:
            sel = [e for e in self._items if t0 <= e.t <= t1]
        if not sel:
            return Window(np.zeros(0), np.zeros((0, 12)), np.zeros(0, dtype=bool))
        return Window(
            np.array([e.t for e in sel]),
            np.stack([e.angles for e in sel]),
            np.array([e.person for e in sel], dtype=bool),
        )
