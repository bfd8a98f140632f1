"""Audio across an ASR restart: held while ASR is gone, re-sent when it is back.

Audio has no history on the bus (its QoS keeps only the latest chunk), so what is
said while ASR restarts would reach nobody and leave no trace. Both audio bridges
(``medgest bridge audio``, apps.bridges.audio, and the robot's ``medgest bridge
naoqi``, apps.bridges.naoqi) send every chunk through an ``AudioOutbox``,
which keeps the last ``keep_s`` seconds of chunks. While ASR is gone (``asr_gone``:
its liveliness token went), chunks are held instead of sent. When the restarted ASR is ready (``asr_ready``: its first
ServiceState, which it publishes only once it has subscribed), the outbox re-sends,
in order, every kept chunk after the end of the last sentence ASR published
(``on_utterance``): the audio said during the outage and the sentence ASR was
hearing when it died. An outage longer than ``keep_s`` loses its oldest audio:
logged once per outage and counted (``chunks_dropped``, ``dropped_ms``) in the
bridge's ServiceState. When the same ASR instance comes back (its token only
lapsed), it gets only what was held, so nothing is heard twice.
"""

from __future__ import annotations

import logging
import threading
from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import zenoh

from common import keys
from common.messages import AudioChunk, Utterance

if TYPE_CHECKING:
    from common.bus import Bus

log = logging.getLogger(__name__)


@dataclass
class _Kept:
    chunk: AudioChunk
    sent: bool


class AudioOutbox:
    def __init__(self, send: Callable[[AudioChunk], None], keep_s: float = 30.0):
        self.send = send
        self.keep_s = keep_s
        self.counters: Counter[str] = Counter()
        self.asr_up: bool | None = None  #: None: not known yet (send as it comes)
        self.heard_until = float("-inf")  #: end of the last sentence ASR published (audio clock)
        self._kept: deque[_Kept] = deque()
        self._lock = threading.Lock()
        self._dropping = False

    def put(self, chunk: AudioChunk) -> None:
        with self._lock:
            held = self.asr_up is False
            self._kept.append(_Kept(chunk, sent=not held))
            self._trim(chunk.t1)
            if held:
                self.counters["chunks_held"] += 1
                return
            self.send(chunk)
            self.counters["chunks_sent"] += 1

    def on_utterance(self, u: Utterance) -> None:
        with self._lock:
            self.heard_until = max(self.heard_until, u.t1)

    def asr_gone(self) -> None:
        with self._lock:
            if self.asr_up is False:
                return
            self.asr_up, self._dropping = False, False
            self.counters["asr_outages"] += 1
        log.warning("asr is gone: holding up to %g s of audio until it is back", self.keep_s)

    def asr_ready(self, restarted: bool = True) -> None:
        """ASR is back: a new instance (``restarted``) gets every kept chunk after the
        end of the last sentence published; the same one back only what was held."""
        with self._lock:
            if self.asr_up is not False:
                self.asr_up = True
                return
            again = [k for k in self._kept if (k.chunk.t1 > self.heard_until if restarted else not k.sent)]
            for k in again:
                self.send(k.chunk)
                k.sent = True
            self.asr_up = True
            self.counters["chunks_resent"] += len(again)
            seconds = sum(len(k.chunk.samples) / k.chunk.sample_rate for k in again)
            dropped_ms = self.counters["dropped_ms"]
        log.info(
            "asr is back (%s): re-sent %d chunks (%.1f s); %.1f s dropped so far",
            "restarted" if restarted else "the same instance",
            len(again),
            seconds,
            dropped_ms / 1000.0,
        )

    def stats(self) -> dict[str, int]:
        with self._lock:
            names = ("chunks_sent", "chunks_held", "chunks_resent", "chunks_dropped", "dropped_ms", "asr_outages")
            return {**{n: self.counters[n] for n in names}, "held_now": sum(not k.sent for k in self._kept)}

    def _trim(self, newest_t1: float) -> None:
        while self._kept and self._kept[0].chunk.t1 < newest_t1 - self.keep_s:
            k = self._kept.popleft()
            if k.sent:
                continue
            self.counters["chunks_dropped"] += 1
            self.counters["dropped_ms"] += int(round(1000.0 * len(k.chunk.samples) / k.chunk.sample_rate))
            if not self._dropping:
                self._dropping = True
                log.warning("asr still gone after %g s: dropping the oldest held audio (counted)", self.keep_s)


class AsrWatch:
    """Tells ``outbox`` when the robot's ASR goes (its last liveliness token goes) and
    when it is ready again (its first ServiceState after that: it publishes one only
    once it has subscribed to audio), whether that is a new instance (a restart: it
    heard nothing of what was sent) or the same one back, and the end of each sentence
    it publishes. Use with ``with``."""

    def __init__(self, bus: Bus, robot: str, outbox: AudioOutbox):
        self.bus, self.robot, self.outbox = bus, robot, outbox
        self._live: set[str] = set()
        self._before: set[str] = set()  #: the instances known when ASR went
        self._lock = threading.Lock()
        self._subs: list[Any] = []

    def __enter__(self) -> AsrWatch:
        for robot in (self.robot, "all"):  # an ASR for every robot announces and reports under "all"
            key = keys.alive_key(robot, "asr", "*")
            self._subs.append(self.bus.session.liveliness().declare_subscriber(key, self._token, history=True))
            self.bus.subscribe_raw(keys.state_key(robot, "asr"), self._state)
        self.bus.subscribe(keys.UTTERANCE, Utterance, self.outbox.on_utterance, robot=self.robot)
        return self

    def __exit__(self, *exc: Any) -> None:
        for s in self._subs:
            s.undeclare()
        self._subs.clear()

    def _token(self, sample: Any) -> None:
        parsed = keys.parse_alive(str(sample.key_expr))
        if parsed is None:
            return
        with self._lock:
            if sample.kind == zenoh.SampleKind.DELETE:
                self._live.discard(parsed[2])
                gone = not self._live
                if gone:
                    self._before.add(parsed[2])
            else:
                self._live.add(parsed[2])
                gone = False
        if gone:
            self.outbox.asr_gone()

    def _state(self, _sample: Any) -> None:
        with self._lock:
            if not self._live:
                return
            restarted = bool(self._live - self._before)
        self.outbox.asr_ready(restarted)


def outbox_for(bus: Bus, keep_s: float = 30.0) -> AudioOutbox:
    return AudioOutbox(lambda chunk: bus.publish(keys.AUDIO, chunk), keep_s)
