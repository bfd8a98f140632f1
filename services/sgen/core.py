"""sgen's pure core (no zenoh): pair utterances with labels, make trajectories.

Utterances are cached by (robot, id), at most ``max_cached_utterances`` per robot (one
busy robot cannot evict another's sentences); an evicted one is logged and counted. A label
that arrives first waits ``pending_label_s`` for its utterance. Each NEITHER or
UNKNOWN pair becomes one job (once per utterance); CONSENT and INSTRUCTION are
mimic's and ignored here.
"""

from __future__ import annotations

import logging
import time
from collections import Counter, OrderedDict
from dataclasses import dataclass

from common.messages import Label, SpeechAct, Trajectory, Utterance
from services.sgen.config import Settings
from services.sgen.generators import Generator, GestureRequest, seed_for

log = logging.getLogger(__name__)

SGEN_LABELS = frozenset({SpeechAct.NEITHER, SpeechAct.UNKNOWN})
_DONE_MEMORY = 1024


@dataclass(frozen=True)
class Job:
    utterance: Utterance
    label: Label


class SgenCore:
    def __init__(self, settings: Settings, clock=time.monotonic):
        self.settings = settings
        self.clock = clock
        self.counters: Counter[str] = Counter()
        self._utts: OrderedDict[tuple[str, str], Utterance] = OrderedDict()
        self._pending: OrderedDict[tuple[str, str], tuple[Label, float]] = OrderedDict()
        self._done: OrderedDict[tuple[str, str], None] = OrderedDict()

    def _expire(self) -> None:
        now = self.clock()
        while self._pending:
            key, (_label, t) = next(iter(self._pending.items()))
            if now - t <= self.settings.pending_label_s:
                break
            self._pending.popitem(last=False)
            self.counters["labels_expired"] += 1
            log.warning("label for %s expired: its utterance never arrived", key[1])

    def _job(self, key: tuple[str, str], utt: Utterance, label: Label) -> Job | None:
        if key in self._done:
            self.counters["duplicates"] += 1
            return None
        self._done[key] = None
        while len(self._done) > _DONE_MEMORY:
            self._done.popitem(last=False)
        return Job(utt, label)

    def on_utterance(self, utt: Utterance) -> Job | None:
        self._expire()
        key = (utt.robot, utt.utterance_id)
        self._utts[key] = utt
        self._utts.move_to_end(key)
        mine = [k for k in self._utts if k[0] == utt.robot]
        for old in mine[: max(0, len(mine) - self.settings.max_cached_utterances)]:
            del self._utts[old]
            self.counters["utterances_evicted"] += 1
            log.warning(
                "utterance %s evicted before its label came (over %d cached for %s)",
                old[1],
                self.settings.max_cached_utterances,
                old[0],
            )
        pending = self._pending.pop(key, None)
        return self._job(key, utt, pending[0]) if pending else None

    def on_label(self, label: Label) -> Job | None:
        self._expire()
        if label.label not in SGEN_LABELS:
            self.counters["labels_ignored"] += 1
            return None
        key = (label.robot, label.utterance_id)
        utt = self._utts.get(key)
        if utt is None:
            self._pending[key] = (label, self.clock())
            self.counters["labels_pending"] += 1
            return None
        return self._job(key, utt, label)

    def request(self, job: Job) -> GestureRequest:
        u = job.utterance
        return GestureRequest(
            u.utterance_id,
            u.text,
            u.audio,
            u.sample_rate,
            float(u.t1 - u.t0),
            seed_for(u.utterance_id, self.settings.seed),
            u.robot,
            u.t0,
            u.t1,
        )

    def trajectory(self, job: Job, generator: Generator) -> Trajectory:
        g = generator.generate(self.request(job))
        info = {**g.info, "label": job.label.label.value}
        return Trajectory(
            robot=job.utterance.robot,
            utterance_id=job.utterance.utterance_id,
            source="sgen",
            times=g.times,
            angles=g.angles,
            info=info,
        )

    def stats(self) -> dict[str, int]:
        return {"cached": len(self._utts), "pending_labels": len(self._pending), **self.counters}
