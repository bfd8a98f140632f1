"""From a model's logits to a decision: temperature scaling, the gesture threshold, and
the label rule the embedded backend applies. Pure numpy, shared by training (which
chooses the numbers on validation conversations) and the service (which applies them).

The decision is two-stage, as the robot's is: first *gesture or not* (CONSENT or
INSTRUCTION vs NEITHER), by P(CONSENT) + P(INSTRUCTION) >= ``threshold``; then, for a
gesture, whichever of CONSENT and INSTRUCTION is likelier."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from services.gsd.backend import LABELS

NEITHER = LABELS.index("NEITHER")
TEMPERATURES = np.exp(np.linspace(np.log(0.25), np.log(8.0), 241))
THRESHOLDS = np.round(np.arange(0.05, 0.951, 0.01), 2)


def softmax(logits: np.ndarray, temperature: float = 1.0) -> np.ndarray:
    z = np.atleast_2d(logits).astype(np.float64) / temperature
    z -= z.max(axis=1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=1, keepdims=True)


def fit_temperature(logits: np.ndarray, y: np.ndarray) -> float:
    """The temperature that minimises the negative log-likelihood of ``y`` (grid search:
    deterministic, no optimiser to tune)."""
    nll = [-np.log(softmax(logits, t)[np.arange(len(y)), y] + 1e-12).mean() for t in TEMPERATURES]
    return float(TEMPERATURES[int(np.argmin(nll))])


def decide(p: np.ndarray, threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """(label index, confidence) per row of probabilities ``p`` (n, 3)."""
    p = np.atleast_2d(p)
    gesture = 1.0 - p[:, NEITHER]
    pos = p.copy()
    pos[:, NEITHER] = -1.0
    k = np.where(gesture >= threshold, pos.argmax(axis=1), NEITHER)
    conf = np.where(k == NEITHER, p[:, NEITHER], p[np.arange(len(p)), k])
    return k, conf


def gesture_f1(gold: Sequence[str], pred: Sequence[str]) -> dict[str, float]:
    """Precision, recall and F1 of the gesture decision (CONSENT or INSTRUCTION vs NEITHER;
    UNKNOWN goes the arbiter's default way, co-speech, so it counts as NEITHER)."""
    g = np.array([x in ("CONSENT", "INSTRUCTION") for x in gold])
    q = np.array([x in ("CONSENT", "INSTRUCTION") for x in pred])
    tp = float((g & q).sum())
    prec = tp / q.sum() if q.sum() else 0.0
    rec = tp / g.sum() if g.sum() else 0.0
    f1 = 2 * prec * rec / (prec + rec) if prec + rec else 0.0
    return {"precision": prec, "recall": rec, "f1": f1}


def choose_threshold(p: np.ndarray, y: np.ndarray) -> float:
    """The gesture threshold with the best gesture F1 on (p, y); ties go to the one
    nearest 0.5."""
    gold = [LABELS[i] for i in y]
    best, best_key = 0.5, (-1.0, 0.0)
    for th in THRESHOLDS:
        k, _ = decide(p, float(th))
        key = (round(gesture_f1(gold, [LABELS[i] for i in k])["f1"], 6), -abs(float(th) - 0.5))
        if key > best_key:
            best, best_key = float(th), key
    return best


def coverage_curve(p: np.ndarray, y: np.ndarray, threshold: float, points: int = 21) -> list[dict[str, float]]:
    """Accuracy of the labels kept when those under a confidence floor become UNKNOWN."""
    k, conf = decide(p, threshold)
    out = []
    for floor in np.linspace(0.0, 1.0, points):
        keep = conf >= floor
        out.append(
            {
                "floor": round(float(floor), 3),
                "coverage": float(keep.mean()),
                "accuracy": float((k[keep] == y[keep]).mean()) if keep.any() else 1.0,
            }
        )
    return out
