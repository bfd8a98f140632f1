"""A recording as the console's source: every message of an MCAP file made by
``medgest record``, on a timeline the page scrubs (seek) or plays.

Seeking rebuilds the state from the start up to the time asked for; playing feeds
what lies between the last time shown and now. Liveliness is not recorded: a
service counts as alive from its first message in the recording (its service state,
or a stream only it publishes: asr/utterance, gsd/label, a trajectory, motion/*).
Messages that do not decode are counted and skipped.
"""

from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from apps.console.model import ALL_ROBOTS, ConsoleState
from common.codec import DecodeError, decode
from common.messages import Label, Message, MotionState, Outcome, ServiceState, Trajectory, Utterance
from common.recording import read

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Entry:
    t: float  #: seconds from the first message
    wall: float  #: Unix seconds when it was recorded
    msg: Message


def load(path: str | Path) -> tuple[list[Entry], int]:
    """The decodable messages of a recording in time order, and how many did not decode
    (RecordingError when the file cannot be read at all)."""
    entries: list[Entry] = []
    bad = 0
    t0: int | None = None
    for rec in read(path):
        t0 = rec.t_ns if t0 is None else t0
        try:
            msg: Message = decode(rec.payload)
        except DecodeError as exc:
            bad += 1
            log.debug("%s: skipped a message on %s: %s", path, rec.key, exc)
            continue
        entries.append(Entry((rec.t_ns - t0) / 1e9, rec.t_ns / 1e9, msg))
    return entries, bad


def service_of(msg: Message) -> str | None:
    """The service that published ``msg``, where only one does."""
    if isinstance(msg, ServiceState):
        return msg.service
    if isinstance(msg, Trajectory):
        return msg.source if msg.source in ("mimic", "sgen") else "motion"
    if isinstance(msg, (MotionState, Outcome)):
        return "motion"
    return {Utterance: "asr", Label: "gsd"}.get(type(msg))


def robots_in(entries: list[Entry]) -> list[str]:
    return sorted({e.msg.robot for e in entries if e.msg.robot != ALL_ROBOTS})


class Replay:
    """The timeline of ``entries`` feeding ``state``; ``seek``, ``play`` and ``info`` for the page."""

    def __init__(self, state: ConsoleState, entries: list[Entry], source: str = "", skipped: int = 0):
        self.state = state
        self.entries = entries
        self.source = source
        self.skipped = skipped
        self.duration = entries[-1].t if entries else 0.0
        self.start_wall = entries[0].wall if entries else 0.0
        self._t = 0.0
        self._next = 0  #: index of the first entry not yet fed
        self._speed = 0.0
        self._lock = threading.RLock()  # listeners told while feeding may ask for info()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def seek(self, t: float) -> None:
        with self._lock:
            t = min(max(t, 0.0), self.duration)
            if t < self._t or self._next == 0:
                self.state.reset()
                self._next = 0
            self._feed_to(t)

    def _feed_to(self, t: float) -> None:
        while self._next < len(self.entries) and self.entries[self._next].t <= t:
            e = self.entries[self._next]
            service = service_of(e.msg)
            if service is not None:
                self.state.on_alive(e.msg.robot, service, "recorded", True, e.wall)
            self.state.on_message(e.msg, e.wall)
            self._next += 1
        self._t = t
        self.state.touch()

    def play(self, speed: float) -> None:
        with self._lock:
            self._speed = speed
        if speed > 0 and (self._thread is None or not self._thread.is_alive()):
            self._thread = threading.Thread(target=self._run, name="console-replay", daemon=True)
            self._thread.start()

    def _run(self) -> None:
        last = time.monotonic()
        while not self._stop.wait(0.05):
            now = time.monotonic()
            with self._lock:
                if self._speed <= 0:
                    return
                t = min(self._t + (now - last) * self._speed, self.duration)
                self._feed_to(t)
                if t >= self.duration:
                    self._speed = 0.0
                    self.state.touch()
                    return
            last = now

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(2.0)

    def info(self) -> dict[str, Any]:
        with self._lock:
            return {
                "source": self.source,
                "t": round(self._t, 3),
                "duration": round(self.duration, 3),
                "start_wall": self.start_wall,
                "speed": self._speed,
                "messages": len(self.entries),
                "shown": self._next,
                "skipped": self.skipped,
            }
