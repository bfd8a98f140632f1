"""The default backend: MiniLM sentence embedding + rule features -> trained
logistic-regression head. CPU only, no server, never UNKNOWN."""
from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np

from services.gsd import rules
from services.gsd.backend import LABELS, Prediction
from services.gsd.head import Head, fit, sha_of

log = logging.getLogger(__name__)

RULE_SCALE = 1.0  #: rule features enter the head at this scale (embeddings are unit vectors)


def featurise(emb: np.ndarray, texts: list[str], rule_scale: float = RULE_SCALE) -> np.ndarray:
    r = np.stack([rules.features(t) for t in texts]) * rule_scale
    return np.hstack([emb.astype(np.float32), r.astype(np.float32)])


class EmbeddedBackend:
    name = "embedded"

    def __init__(self, head: Head, embedder=None, threads: int = 2):
        from services.gsd.embed import Embedder

        self.head = head
        self.embedder = embedder or Embedder(threads=threads)
        self.model = head.model_id
        self._scale = float(head.info.get("rule_scale", RULE_SCALE))
        if head.W.shape[0] != self.embedder.dim + rules.N_FEATURES:
            raise ValueError(f"head expects {head.W.shape[0]} features, this build makes "
                             f"{self.embedder.dim + rules.N_FEATURES}: retrain it (medgest gsd train)")

    def classify(self, text: str) -> Prediction:
        x = featurise(self.embedder.encode_one(text)[None, :], [text], self._scale)
        p = self.head.proba(x)[0]
        k = int(np.argmax(p))
        return Prediction(self.head.labels[k], float(p[k]), self.name, self.model)


def from_settings(settings) -> EmbeddedBackend:
    return EmbeddedBackend(Head.load(settings.head_path), threads=settings.onnx_threads)


def train(rows: list[tuple[str, str]], embedder=None, l2: float = 3e-3, epochs: int = 600,
          rule_scale: float = RULE_SCALE) -> Head:
    """Fit a head on (text, label) rows; the embedder is built if not given."""
    from services.gsd.embed import MODEL_ID, Embedder

    embedder = embedder or Embedder()
    texts = [t for t, _ in rows]
    y = np.array([LABELS.index(lab) for _, lab in rows])
    t0 = time.perf_counter()
    x = featurise(embedder.encode(texts), texts, rule_scale)
    W, b = fit(x, y, n_classes=len(LABELS), l2=l2, epochs=epochs, class_balance=False)
    head = Head(W, b, LABELS, {
        "embedder": MODEL_ID, "rules": rules.MODEL_ID, "rule_features": list(rules.FEATURE_NAMES + rules.DECISION_NAMES),
        "rule_scale": rule_scale, "l2": l2, "class_balance": False, "epochs": epochs, "n": len(rows),
        "counts": {lab: int((y == i).sum()) for i, lab in enumerate(LABELS)}, "train_sha": sha_of(rows)})
    acc = float((np.argmax(head.proba(x), axis=1) == y).mean())
    head.info["train_accuracy"] = round(acc, 4)
    log.info("trained head on %d sentences in %.1f s (train accuracy %.3f)", len(rows),
             time.perf_counter() - t0, acc)
    return head


def default_head_path() -> Path:
    from services.gsd.config import DEFAULT_HEAD

    return DEFAULT_HEAD
