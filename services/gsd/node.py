"""gsd node: one label per utterance.

CONTRACT
--------
Reads   ``medgest/<robot>/asr/utterance``  common.messages.Utterance (its ``text``), for the
        service's robot, or ``medgest/*/asr/utterance`` (every robot) when ``all_robots``.
Writes  ``medgest/<utt.robot>/gsd/label``  common.messages.Label, exactly one per accepted
        utterance, on the utterance's own robot:
          label          CONSENT | INSTRUCTION | NEITHER, or UNKNOWN with a ``reason``
                         (text that is binary, not English, or under ``unknown_below``;
                         an LLM that answered off-label or could not be reached)
          confidence     [0, 1], calibrated, of the backend that decided
          backend        which backend decided (cascade: ``embedded`` or ``ollama``)
          model          the model behind it (classifier bundle id, or the Ollama model)
          latency_ms     classification time of this sentence
          t0, t1, text   copied from the utterance (mimic cuts its camera window from t0/t1)
          utterance_stamp  the utterance's stamp (the arbiter measures latency from it)
        ``medgest/<robot>/state/gsd``  common.messages.ServiceState every ``state_period_s``:
        counters (received, published, rejected, handler_errors, busy_max_ms: the longest
        one sentence kept the worker) and info (backend, model, backend_errors, unknown
        answers by reason, queue).
Context  the previous utterance of the same robot, when it ended at most
        ``context_max_gap_s`` before this one began, is passed to the backend (the
        embedded model reads it only if it was trained to).
Rejects (logged, counted in bus.counters['rejected'], the service keeps running):
        undecodable or invalid utterances (common.bus), utterances whose text has no words,
        utterances beyond the ``queue_size`` backlog.
Settings  services.gsd.config.Settings (table [gsd]): backend=embedded (embedded | ollama |
        cascade), all_robots=false, model_path, onnx_threads=2, unknown_below=0,
        context_max_gap_s=30, ollama_host, ollama_model=qwen3:8b, ollama_timeout_s=30,
        ollama_retries=2, cascade_threshold=0.75, queue_size=64, state_period_s=1.
Privacy  sentence text is logged at DEBUG only.
The backend (and its model) loads in ``run()``, never at import.
"""

from __future__ import annotations

import logging
import queue
import threading

from common import keys
from common.bus import Bus
from common.messages import Utterance
from common.service import StatePublisher, from_queue, work
from services.gsd.backend import Backend
from services.gsd.config import Settings
from services.gsd.core import Rejected, label_for
from services.gsd.factory import make_backend

log = logging.getLogger(__name__)


class GsdNode:
    """Zenoh callback -> bounded queue -> one worker thread that classifies and publishes."""

    def __init__(self, settings: Settings, bus: Bus, backend: Backend):
        self.settings, self.bus, self.backend = settings, bus, backend
        self._queue: queue.Queue[Utterance] = queue.Queue(maxsize=settings.queue_size)
        self.backend_errors = 0  #: labels that are UNKNOWN because the backend could not answer
        self._last: dict[str, Utterance] = {}  #: per robot, the utterance before (the context)

    def on_utterance(self, utt: Utterance) -> None:
        try:
            self._queue.put_nowait(utt)
        except queue.Full:
            self.bus.reject(keys.UTTERANCE, f"queue full ({self.settings.queue_size}): {utt.utterance_id} dropped")

    def context_for(self, utt: Utterance) -> str:
        prev = self._last.get(utt.robot)
        self._last[utt.robot] = utt
        if prev is None or not 0 <= utt.t0 - prev.t1 <= self.settings.context_max_gap_s:
            return ""
        return prev.text

    def handle(self, utt: Utterance) -> None:
        try:
            label = label_for(self.backend, utt, self.context_for(utt))
        except Rejected as exc:
            self.bus.reject(keys.UTTERANCE, str(exc))
            return
        if label.label.value == "UNKNOWN" and label.confidence == 0.0:
            self.backend_errors += 1
        self.bus.publish(keys.LABEL, label, robot=utt.robot)
        log.info(
            "%s %s %.2f (%s, %.1f ms) %s",
            utt.utterance_id,
            label.label.value,
            label.confidence,
            label.backend,
            label.latency_ms,
            label.reason,
        )
        log.debug("%s text: %s", utt.utterance_id, utt.text[:80])

    def loop(self, stop: threading.Event) -> None:
        work(
            from_queue(self._queue),
            self.handle,
            self.bus,
            stop,
            describe=lambda u: f"labelling {u.utterance_id}",
            logger=log,
        )

    def info(self) -> dict:
        return {
            "backend": self.backend.name,
            "backend_errors": self.backend_errors,
            "model": getattr(self.backend, "model", ""),
            "unknown": dict(getattr(self.backend, "refused", {})),
            "queue": self._queue.qsize(),
            "all_robots": self.settings.all_robots,
        }


def run(settings: Settings, bus: Bus, stop: threading.Event, backend: Backend | None = None) -> None:
    if backend is None:
        try:
            backend = make_backend(settings.backend, settings)
        except ValueError as exc:  # ModelError and unknown names are ValueErrors
            log.error("cannot start the %s backend: %s", settings.backend, exc)
            raise SystemExit(2) from None
    node = GsdNode(settings, bus, backend)
    robot = keys.ANY_ROBOT if settings.all_robots else bus.robot
    bus.subscribe(keys.UTTERANCE, Utterance, node.on_utterance, robot=robot)
    StatePublisher(bus, settings.state_period_s, extra=node.info).start(stop)
    log.info("gsd labelling utterances of %s with %s (%s)", robot, backend.name, getattr(backend, "model", ""))
    node.loop(stop)
