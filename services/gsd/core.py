"""The pure core of the service: one utterance in, one Label out (no zenoh)."""

from __future__ import annotations

import logging
import re
import time

from common.messages import Label, SpeechAct, Utterance
from services.gsd.backend import Backend, BackendError

log = logging.getLogger(__name__)
_WORD = re.compile(r"\w")


class Rejected(ValueError):
    """An utterance the classifier cannot label (reason in the message)."""


def check_text(utt: Utterance) -> str:
    text = " ".join(utt.text.split())
    if not _WORD.search(text):
        raise Rejected(f"utterance {utt.utterance_id}: text has no words ({utt.text[:40]!r})")
    return text


def label_for(backend: Backend, utt: Utterance, context: str = "") -> Label:
    """Classify ``utt`` (after ``context``, the robot's sentence before it) and build its
    Label (t0, t1, text and the utterance's stamp copied).

    A backend that cannot answer (an LLM server down) gives UNKNOWN with confidence 0,
    so the utterance still gets exactly one label; Rejected propagates."""
    text = check_text(utt)
    start = time.perf_counter()
    try:
        p = backend.classify(text, context)
        label, conf, used, model, reason = p.label, p.confidence, p.backend, p.model, p.reason
    except BackendError as exc:
        log.warning("backend %s failed on %s: %s", backend.name, utt.utterance_id, exc)
        label, conf, used, model = "UNKNOWN", 0.0, backend.name, getattr(backend, "model", "")
        reason = str(exc)
    latency_ms = (time.perf_counter() - start) * 1000.0
    return Label(
        robot=utt.robot,
        utterance_id=utt.utterance_id,
        label=SpeechAct(label),
        confidence=min(max(conf, 0.0), 1.0),
        backend=used,
        model=model,
        latency_ms=latency_ms,
        t0=utt.t0,
        t1=utt.t1,
        text=utt.text,
        utterance_stamp=utt.stamp,
        reason=reason[:200],
    )
