"""Scores a backend on a labelled TSV: the metrics the issue asks for, per-sentence
latency and the process's peak RSS, plus a confusion-matrix PNG. Pure apart from
the optional plot (matplotlib, Agg)."""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np

from services.gsd.backend import LABELS, UNKNOWN, Backend
from services.gsd.calibrate import gesture_f1

log = logging.getLogger(__name__)
COLUMNS = LABELS + (UNKNOWN,)


def peak_rss_mb() -> float:
    import resource
    import sys

    ru = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return ru / (1024 * 1024) if sys.platform == "darwin" else ru / 1024


def metrics(gold: list[str], pred: list[str]) -> dict:
    """accuracy, weighted/macro scores over the gold classes, per-class, confusion (gold x COLUMNS)."""
    if len(gold) != len(pred) or not gold:
        raise ValueError("need as many predictions as gold labels, at least one")
    conf = {g: {c: 0 for c in COLUMNS} for g in LABELS}
    for g, p in zip(gold, pred):
        conf[g][p if p in COLUMNS else UNKNOWN] += 1
    n = len(gold)
    per_class = {}
    for c in LABELS:
        tp = conf[c][c]
        support = sum(conf[c].values())
        predicted = sum(conf[g][c] for g in LABELS)
        prec = tp / predicted if predicted else 0.0
        rec = tp / support if support else 0.0
        f1 = 2 * prec * rec / (prec + rec) if prec + rec else 0.0
        per_class[c] = {"precision": prec, "recall": rec, "f1": f1, "support": support}
    present = [c for c in LABELS if per_class[c]["support"]]
    w = {c: per_class[c]["support"] / n for c in LABELS}
    return {
        "n": n,
        "accuracy": sum(g == p for g, p in zip(gold, pred)) / n,
        "weighted_precision": sum(w[c] * per_class[c]["precision"] for c in LABELS),
        "weighted_recall": sum(w[c] * per_class[c]["recall"] for c in LABELS),
        "weighted_f1": sum(w[c] * per_class[c]["f1"] for c in LABELS),
        "macro_f1": float(np.mean([per_class[c]["f1"] for c in present])),
        "per_class": per_class,
        "confusion": conf,
        "unknown": sum(p not in LABELS for p in pred),
        "gesture": gesture_f1(gold, pred),
    }


def bootstrap_ci(
    gold: list[str], pred: list[str], resamples: int = 2000, seed: int = 0, level: float = 0.95
) -> dict[str, list[float]]:
    """Percentile bootstrap interval of weighted, macro and gesture-decision F1 over
    sentences: how far the scores of a few hundred sentences can move by the luck of the
    draw (a split with 4 CONSENT moves macro F1 by ~0.1 per sentence). Deterministic for
    a given seed."""
    if len(gold) != len(pred) or not gold:
        raise ValueError("need as many predictions as gold labels, at least one")
    k = len(LABELS)
    g = np.array([LABELS.index(x) for x in gold])
    p = np.array([LABELS.index(x) if x in LABELS else k for x in pred])  # k: UNKNOWN, never right
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(g), size=(resamples, len(g)))
    gi, pi = g[idx], p[idx]
    support = np.stack([(gi == c).sum(1) for c in range(k)], 1).astype(float)
    predicted = np.stack([(pi == c).sum(1) for c in range(k)], 1).astype(float)
    tp = np.stack([((gi == c) & (pi == c)).sum(1) for c in range(k)], 1).astype(float)
    with np.errstate(divide="ignore", invalid="ignore"):
        f1 = np.where(support + predicted > 0, 2 * tp / (support + predicted), 0.0)
    weighted = (f1 * support).sum(1) / len(g)
    present = support > 0
    macro = (f1 * present).sum(1) / present.sum(1)
    gold_pos, pred_pos = gi != LABELS.index("NEITHER"), (pi != LABELS.index("NEITHER")) & (pi != k)
    g_tp = (gold_pos & pred_pos).sum(1).astype(float)
    with np.errstate(divide="ignore", invalid="ignore"):
        # a resample with no gesture sentence, gold or predicted, has no gesture error to make
        gesture = np.where(gold_pos.sum(1) + pred_pos.sum(1) > 0, 2 * g_tp / (gold_pos.sum(1) + pred_pos.sum(1)), 1.0)
    lo, hi = (1 - level) / 2 * 100, (1 + level) / 2 * 100
    return {
        name: [float(np.percentile(v, lo)), float(np.percentile(v, hi))]
        for name, v in (("weighted_f1", weighted), ("macro_f1", macro), ("gesture_f1", gesture))
    }


def run_eval(backend: Backend, rows: list[tuple[str, str, str]], progress: bool = True) -> tuple[dict, list[dict]]:
    """Classify every (text, gold, context) row one at a time, as the service does;
    metrics + per-row records."""
    from tqdm import tqdm

    preds, lat, records = [], [], []
    for text, gold, context in tqdm(
        rows, desc=f"gsd eval ({backend.name})", unit="sent", disable=not progress, mininterval=0.5
    ):
        t0 = time.perf_counter()
        p = backend.classify(text, context)
        ms = (time.perf_counter() - t0) * 1000.0
        preds.append(p.label)
        lat.append(ms)
        records.append(
            {
                "text": text,
                "gold": gold,
                "label": p.label,
                "confidence": round(p.confidence, 4),
                "backend": p.backend,
                "model": p.model,
                "reason": p.reason,
                "latency_ms": round(ms, 3),
            }
        )
    out = metrics([g for _, g, _ in rows], preds)
    out.update(
        {
            "backend": backend.name,
            "model": getattr(backend, "model", ""),
            "latency_ms_p50": float(np.percentile(lat, 50)),
            "latency_ms_p95": float(np.percentile(lat, 95)),
            "peak_rss_mb": peak_rss_mb(),
            "decided_by": {b: sum(r["backend"] == b for r in records) for b in sorted({r["backend"] for r in records})},
            "ci95": bootstrap_ci([g for _, g, _ in rows], preds),
        }
    )
    return out, records


SCORE_HEADER = "| n | gesture F1 (95 % CI) | gesture P / R | macro F1 (95 % CI) | weighted F1 |"


def score_cells(s: dict) -> str:
    """The cells of SCORE_HEADER for one result of ``metrics`` + ``bootstrap_ci``."""
    ci, g = s["ci95"], s["gesture"]
    gci, mci = ci["gesture_f1"], ci["macro_f1"]
    return (
        f"| {s['n']} | {g['f1']:.3f} ({gci[0]:.3f}-{gci[1]:.3f}) | {g['precision']:.3f} / {g['recall']:.3f} "
        f"| {s['macro_f1']:.3f} ({mci[0]:.3f}-{mci[1]:.3f}) | {s['weighted_f1']:.3f} |"
    )


def plot_confusion(result: dict, path: str | Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = np.array([[result["confusion"][g][c] for c in COLUMNS] for g in LABELS])
    fig, ax = plt.subplots(figsize=(5.6, 4.2), dpi=120)
    ax.imshow(m, cmap="Blues")
    ax.set_xticks(range(len(COLUMNS)), COLUMNS, rotation=20)
    ax.set_yticks(range(len(LABELS)), LABELS)
    ax.set_xlabel("predicted")
    ax.set_ylabel("gold")
    for i in range(m.shape[0]):
        for j in range(m.shape[1]):
            ax.text(j, i, str(m[i, j]), ha="center", va="center", color="white" if m[i, j] > m.max() / 2 else "black")
    ax.set_title(f"{result.get('backend', '')}: weighted F1 {result['weighted_f1']:.3f}, n={result['n']}")
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


def plot_coverage(curve: list[dict], path: str | Path, title: str = "") -> None:
    """Accuracy of the answers kept against the share kept, as the UNKNOWN floor rises."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.2, 3.8), dpi=120)
    cov = [c["coverage"] for c in curve]
    acc = [c["accuracy"] for c in curve]
    ax.plot(cov, acc, marker="o", ms=3)
    for c in curve[::5]:
        ax.annotate(
            f"{c['floor']:.2f}", (c["coverage"], c["accuracy"]), fontsize=7, xytext=(3, -9), textcoords="offset points"
        )
    ax.set_xlabel("coverage (share of sentences labelled, the rest UNKNOWN)")
    ax.set_ylabel("accuracy of the labels kept")
    ax.set_xlim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.set_title(title or "confidence floor (unknown_below) on validation conversations", fontsize=9)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
