"""``medgest gsd train`` and the cross-validation benchmark: fine-tune on some
examples, export int8 ONNX, calibrate on validation conversations, score on others.

Everything that chooses a number (temperature, gesture threshold) sees only the
validation examples given; the examples a score is reported on chose nothing."""

from __future__ import annotations

import datetime
import hashlib
import json
import logging
import shutil
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from services.gsd import corpus, encoders
from services.gsd.backend import LABELS
from services.gsd.calibrate import choose_threshold, coverage_curve, decide, fit_temperature, softmax
from services.gsd.corpus import Example
from services.gsd.evaluate import SCORE_HEADER, bootstrap_ci, metrics, plot_confusion, plot_coverage, score_cells
from services.gsd.finetune import TrainConfig, export_onnx, fit
from services.gsd.model import ONNX_NAME, TOKENIZER_NAME, Bundle, OnnxClassifier

log = logging.getLogger(__name__)


def data_id(examples: Sequence[Example]) -> str:
    h = hashlib.sha256()
    for e in examples:
        h.update(f"{e.group}\t{e.context}\t{e.text}\t{e.label}\n".encode())
    return h.hexdigest()[:12]


def predict(bundle: Bundle, clf: OnnxClassifier, examples: Sequence[Example]) -> tuple[list[str], np.ndarray]:
    """(labels, calibrated probabilities) as the service decides them."""
    logits = clf.logits([e.text for e in examples], [e.context for e in examples])
    p = softmax(logits, bundle.temperature)
    k, _ = decide(p, bundle.threshold)
    return [LABELS[i] for i in k], p


def score(gold: Sequence[str], pred: Sequence[str]) -> dict:
    """The numbers every report carries: weighted, macro and gesture F1 with 95 % CIs."""
    m = metrics(list(gold), list(pred))
    return {
        "n": m["n"],
        "counts": {lab: m["per_class"][lab]["support"] for lab in LABELS},
        "weighted_f1": m["weighted_f1"],
        "macro_f1": m["macro_f1"],
        "gesture": m["gesture"],
        "per_class_f1": {lab: m["per_class"][lab]["f1"] for lab in LABELS},
        "confusion": m["confusion"],
        "ci95": bootstrap_ci(list(gold), list(pred)),
    }


def train_bundle(
    train: Sequence[Example], val: Sequence[Example], cfg: TrainConfig, folder: str | Path, progress: bool = True
) -> Bundle:
    """Fine-tune on ``train``, export, and fit temperature and threshold on ``val``."""
    if not val:
        raise ValueError("calibration needs validation examples")
    folder = Path(folder)
    t0 = time.perf_counter()
    net = fit(train, cfg, progress=progress)
    fit_s = time.perf_counter() - t0
    export_onnx(net, folder / ONNX_NAME, encoder=cfg.encoder)
    shutil.copy2(encoders.get(cfg.encoder).folder() / TOKENIZER_NAME, folder / TOKENIZER_NAME)
    bundle = Bundle(folder, use_context=cfg.use_context, encoder=cfg.encoder)
    clf = OnnxClassifier.for_bundle(bundle, cfg.threads)
    yv = np.array([LABELS.index(e.label) for e in val])
    logits = clf.logits([e.text for e in val], [e.context for e in val])
    temperature = fit_temperature(logits, yv)
    p = softmax(logits, temperature)
    threshold = choose_threshold(p, yv)
    bundle.temperature, bundle.threshold = temperature, threshold
    pred = [LABELS[i] for i in decide(p, threshold)[0]]
    bundle.record = {
        "id": data_id(train)[:8] + f"-s{cfg.seed}",
        "config": cfg.as_dict(),
        "train": {"n": len(train), "counts": corpus.counts(train), "data_sha": data_id(train)},
        "validation": {
            "n": len(val),
            "groups": len({e.group for e in val}),
            "score": score([e.label for e in val], pred),
            "coverage": coverage_curve(p, yv, threshold),
        },
        "fit_seconds": round(fit_s, 1),
    }
    bundle.save_meta()
    return bundle


def evaluate_bundle(bundle: Bundle, examples: Sequence[Example], threads: int = 2) -> tuple[dict, list[str]]:
    clf = OnnxClassifier.for_bundle(bundle, threads)
    pred, _ = predict(bundle, clf, examples)
    return score([e.label for e in examples], pred), pred


def train_default(
    folder: str | Path,
    cfg: TrainConfig,
    transcripts: str | Path = corpus.TRANSCRIPTS,
    extra: Sequence[Path] = (),
    progress: bool = True,
) -> Bundle:
    """The embedded default: train on every open example (and the ``extra`` labelled
    TSVs) but the validation conversations, calibrate on those, report on the frozen
    test and on our held-out written sets, and write the model card."""
    folder = Path(folder)
    tmp = folder.with_name(folder.name + ".new")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    open_, _ = corpus.frozen_split(corpus.transcript_examples(transcripts))
    added = [e for path in extra for e in corpus.tsv_examples(path)]
    train, val = corpus.validation_split([*open_, *corpus.written_examples(), *added], seed=cfg.seed)
    bundle = train_bundle(train, val, cfg, tmp, progress)
    report(bundle, transcripts, cfg.threads)
    if folder.exists():
        shutil.rmtree(folder)
    tmp.rename(folder)
    bundle.folder = folder
    return bundle


def report(bundle: Bundle, transcripts: str | Path = corpus.TRANSCRIPTS, threads: int = 2) -> dict:
    """Score ``bundle`` on the frozen test and our held-out written sets as the references
    stand now, record it, rewrite the model card and the frozen-test confusion matrix.
    Chooses nothing: temperature and threshold stay as validation set them."""
    _, frozen = corpus.frozen_split(corpus.transcript_examples(transcripts))
    frozen_score, _ = evaluate_bundle(bundle, frozen, threads)
    held_score, _ = evaluate_bundle(bundle, corpus.written_examples(corpus.WRITTEN_HELDOUT), threads)
    bundle.record["frozen_test"] = {"groups": len({e.group for e in frozen}), "score": frozen_score}
    bundle.record["written_heldout"] = {"score": held_score}
    bundle.record["date"] = bundle.record.get("date") or datetime.date.today().isoformat()
    bundle.record["scored"] = datetime.date.today().isoformat()
    bundle.save_meta()
    write_card(bundle)
    plot_coverage(bundle.record["validation"]["coverage"], bundle.folder / "coverage.png")
    plot_confusion({"backend": "frozen test", **frozen_score}, bundle.folder / "confusion_frozen.png")
    log.info("frozen test: gesture F1 %.3f, macro F1 %.3f", frozen_score["gesture"]["f1"], frozen_score["macro_f1"])
    return frozen_score


def write_card(bundle: Bundle) -> Path:
    """MODEL_CARD.md beside the weights: what it learnt from, how it was split, what it scored."""
    r = bundle.record
    rows = [("validation (chose temperature and threshold)", r["validation"]["score"])]
    if "frozen_test" in r:
        rows.append(
            (f"frozen test ({r['frozen_test']['groups']} conversations, chose nothing)", r["frozen_test"]["score"])
        )
    if "written_heldout" in r:
        rows.append(("our held-out written sets", r["written_heldout"]["score"]))
    text = "\n".join(
        [
            "# gsd classifier: model card",
            "",
            f"- model: `{bundle.model_id}`, trained {r.get('date', '?')} by `medgest gsd train`"
            + (
                f", scored {r['scored']} (`medgest gsd report`)"
                if r.get("scored", r.get("date")) != r.get("date")
                else ""
            ),
            f"- network: {encoders.get(bundle.encoder).title} (encoder `{bundle.encoder}`), mean pooling, linear "
            "layer of 3 logits,",
            "  fine-tuned end to end, exported to ONNX and int8-quantised (onnxruntime dynamic quantisation)",
            f"- reads the previous sentence: {'yes' if bundle.use_context else 'no'}",
            f"- training: {json.dumps(r['config'], sort_keys=True)}",
            f"- data: {r['train']['n']} sentences {json.dumps(r['train']['counts'])}: hand-labelled clinician "
            "sentences of the three shared transcript corpora (references in data/eval_refs.tsv) and our own "
            "written sets (data/written); data sha " + r["train"]["data_sha"],
            f"- calibration: temperature {bundle.temperature:.3f}; the robot mimics when P(CONSENT) + "
            f"P(INSTRUCTION) >= {bundle.threshold:.2f} (both chosen on {r['validation']['groups']} validation "
            "conversations for the best gesture-decision F1)",
            "- splits: whole conversations on one side; the frozen test is 15 % of each corpus's conversations "
            "by a hash of their id (services/gsd/corpus.py)",
            "",
            "| data " + SCORE_HEADER,
            "|---" * 6 + "|",
            *[f"| {name} {score_cells(s)}" for name, s in rows],
            "",
            "Leave-one-corpus-out and grouped cross-validation scores: services/gsd/README.md "
            "(`python -m benchmarks.gsd_crossval`).",
            "",
        ]
    )
    path = bundle.folder / "MODEL_CARD.md"
    path.write_text(text)
    return path
