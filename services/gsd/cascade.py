"""Embedded first; below ``cascade_threshold`` ask the LLM when one is reachable, else
keep the embedded answer. Each Prediction says which backend decided. An LLM that
fails is not asked again for ``cascade_recheck_s`` (no per-sentence timeouts)."""

from __future__ import annotations

import logging
import time

from services.gsd.backend import Backend, BackendError, Prediction

log = logging.getLogger(__name__)


class CascadeBackend:
    name = "cascade"

    def __init__(
        self, first: Backend, llm: Backend, threshold: float = 0.75, recheck_s: float = 30.0, clock=time.monotonic
    ):
        self.first, self.llm, self.threshold, self.recheck_s, self._clock = first, llm, threshold, recheck_s, clock
        self.model = f"{getattr(first, 'model', first.name)} | {getattr(llm, 'model', llm.name)}"
        self._llm_down_until = 0.0 if self._llm_ok() else clock() + recheck_s

    def _llm_ok(self) -> bool:
        check = getattr(self.llm, "available", None)
        return bool(check()) if check else True

    def classify(self, text: str, context: str = "") -> Prediction:
        p = self.first.classify(text, context)
        if p.confidence >= self.threshold or self._clock() < self._llm_down_until:
            return p
        try:
            q = self.llm.classify(text)
        except BackendError as exc:
            log.warning("cascade: %s; keeping %s answers for %.0f s", exc, self.first.name, self.recheck_s)
            self._llm_down_until = self._clock() + self.recheck_s
            return p
        return p if q.label == "UNKNOWN" else q


def from_settings(settings) -> CascadeBackend:
    from services.gsd.embedded import from_settings as embedded
    from services.gsd.llm import from_settings as ollama

    return CascadeBackend(embedded(settings), ollama(settings), settings.cascade_threshold, settings.cascade_recheck_s)
