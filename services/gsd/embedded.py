"""The default backend: the fine-tuned sentence-encoder classifier (int8 ONNX on onnxruntime),
temperature-calibrated, deciding gesture or not by the threshold chosen in training.
CPU only, no server, no torch.

Text it should not guess on gets UNKNOWN with a reason, so the arbiter takes its
default path: no letters, mostly non-Latin script, control characters (binary), or a
calibrated confidence under ``unknown_below``. Text over ``MAX_CHARS`` is cut to its
first and last halves of that (a documented truncation, noted in the reason)."""

from __future__ import annotations

import logging
import re
import threading
import unicodedata
from collections import Counter

from services.gsd.backend import LABELS, UNKNOWN, Prediction
from services.gsd.calibrate import decide, softmax
from services.gsd.model import Bundle, OnnxClassifier

log = logging.getLogger(__name__)

MAX_CHARS = 2000
_LETTER = re.compile(r"[^\W\d_]")


def screen(text: str) -> tuple[str, str]:
    """(kind, reason) when ``text`` is not something to classify, else ("", "")."""
    if any(unicodedata.category(c) == "Cc" and c not in "\t\n\r" for c in text):
        return "binary", "binary text (control characters)"
    letters = _LETTER.findall(text)
    if not letters:
        return "no_letters", "no letters"
    latin = sum(1 for c in letters if "LATIN" in unicodedata.name(c, ""))
    if latin < 0.5 * len(letters):
        return "not_english", "not English text (mostly non-Latin script)"
    return "", ""


def clip(text: str) -> tuple[str, str]:
    """(text to classify, note): long text keeps its start and its end."""
    if len(text) <= MAX_CHARS:
        return text, ""
    half = MAX_CHARS // 2
    return f"{text[:half]} {text[-half:]}", f"truncated from {len(text)} to {MAX_CHARS} characters"


class EmbeddedBackend:
    name = "embedded"

    def __init__(self, bundle: Bundle, threads: int = 2, unknown_below: float = 0.0):
        self.bundle = bundle
        self.model = bundle.model_id
        self.unknown_below = unknown_below
        self._clf = OnnxClassifier.for_bundle(bundle, threads)
        self._lock = threading.Lock()
        self.refused: Counter[str] = Counter()  #: UNKNOWN answers by kind, for the service state

    def _unknown(self, kind: str, reason: str, confidence: float = 0.0) -> Prediction:
        with self._lock:
            self.refused[kind] += 1
        return Prediction(UNKNOWN, confidence, self.name, self.model, reason)

    def classify(self, text: str, context: str = "") -> Prediction:
        kind, why = screen(text)
        if kind:
            return self._unknown(kind, why)
        text, note = clip(text)
        context, _ = clip(context)
        p = softmax(self._clf.logits([text], [context]), self.bundle.temperature)
        k, conf = decide(p, self.bundle.threshold)
        label, confidence = LABELS[int(k[0])], float(conf[0])
        if confidence < self.unknown_below:
            return self._unknown(
                "unsure", f"confidence {confidence:.2f} under unknown_below {self.unknown_below:.2f}", confidence
            )
        return Prediction(label, confidence, self.name, self.model, note)


def from_settings(settings) -> EmbeddedBackend:
    return EmbeddedBackend(Bundle.load(settings.model_path), settings.onnx_threads, settings.unknown_below)
