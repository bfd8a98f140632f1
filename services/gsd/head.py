"""The trained head of the embedded backend: multinomial logistic regression in
numpy over [sentence embedding, rule features]. Weights live in one .npz with the
options that produced them (style.md #3). Pure: no model load, no bus."""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from services.gsd.backend import LABELS


class HeadError(ValueError):
    """A weights file that cannot be used; one line."""


@dataclass
class Head:
    W: np.ndarray  #: (d, 3)
    b: np.ndarray  #: (3,)
    labels: tuple[str, ...] = LABELS
    info: dict = field(default_factory=dict)

    def proba(self, x: np.ndarray) -> np.ndarray:
        z = np.atleast_2d(x) @ self.W + self.b
        z -= z.max(axis=1, keepdims=True)
        e = np.exp(z)
        return e / e.sum(axis=1, keepdims=True)

    @property
    def model_id(self) -> str:
        return f"minilm-int8+rules+logreg:{self.info.get('train_sha', '?')[:10]}"

    def save(self, path: str | Path) -> None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(path, W=self.W.astype(np.float32), b=self.b.astype(np.float32),
                            labels=np.array(self.labels), info=np.array(json.dumps(self.info, sort_keys=True)))

    @classmethod
    def load(cls, path: str | Path) -> "Head":
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                head = cls(W=z["W"].astype(np.float32), b=z["b"].astype(np.float32),
                           labels=tuple(str(s) for s in z["labels"]), info=json.loads(str(z["info"])))
        except FileNotFoundError:
            raise HeadError(f"head weights {path} do not exist (train them: medgest gsd train)") from None
        except (OSError, KeyError, ValueError) as exc:
            raise HeadError(f"head weights {path} are not a gsd head: {exc}") from None
        if head.W.ndim != 2 or head.W.shape[1] != len(head.labels) or head.b.shape != (len(head.labels),):
            raise HeadError(f"head weights {path} have inconsistent shapes {head.W.shape} {head.b.shape}")
        return head


def fit(x: np.ndarray, y: np.ndarray, n_classes: int = 3, l2: float = 1e-3, epochs: int = 600,
        lr: float = 0.05, class_balance: bool = True, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Full-batch Adam on the softmax cross-entropy with L2; deterministic."""
    rng = np.random.default_rng(seed)
    n, d = x.shape
    W = rng.normal(0, 0.01, (d, n_classes)).astype(np.float64)
    b = np.zeros(n_classes)
    counts = np.bincount(y, minlength=n_classes).astype(np.float64)
    cw = (n / (n_classes * np.maximum(counts, 1))) if class_balance else np.ones(n_classes)
    sw = cw[y] / cw[y].sum()
    Y = np.eye(n_classes)[y]
    mW = np.zeros_like(W); vW = np.zeros_like(W); mb = np.zeros_like(b); vb = np.zeros_like(b)
    b1, b2, eps = 0.9, 0.999, 1e-8
    x64 = x.astype(np.float64)
    for t in range(1, epochs + 1):
        z = x64 @ W + b
        z -= z.max(axis=1, keepdims=True)
        p = np.exp(z); p /= p.sum(axis=1, keepdims=True)
        g = (p - Y) * sw[:, None]
        gW = x64.T @ g + l2 * W
        gb = g.sum(axis=0)
        mW = b1 * mW + (1 - b1) * gW; vW = b2 * vW + (1 - b2) * gW ** 2
        mb = b1 * mb + (1 - b1) * gb; vb = b2 * vb + (1 - b2) * gb ** 2
        W -= lr * (mW / (1 - b1 ** t)) / (np.sqrt(vW / (1 - b2 ** t)) + eps)
        b -= lr * (mb / (1 - b1 ** t)) / (np.sqrt(vb / (1 - b2 ** t)) + eps)
    return W.astype(np.float32), b.astype(np.float32)


def sha_of(rows: list[tuple[str, str]]) -> str:
    h = hashlib.sha256()
    for text, label in rows:
        h.update(f"{text}\t{label}\n".encode())
    return h.hexdigest()
