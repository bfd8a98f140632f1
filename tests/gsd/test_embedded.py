"""The embedded backend: MiniLM int8 ONNX embeddings, the committed head, training."""
from __future__ import annotations

import argparse

import numpy as np
import pytest

from services.gsd import rules
from services.gsd.backend import LABELS
from services.gsd.config import DEFAULT_HEAD, Settings
from services.gsd.embedded import EmbeddedBackend, train
from services.gsd.head import Head, HeadError, fit
from tests.gsd.test_rules_metrics import GUIDELINE_EXAMPLES


def test_embeddings_are_unit_vectors_and_similar_for_paraphrases(embedder):
    e = embedder.encode(["Take a deep breath in.", "breathe in deeply", "What is your date of birth?"])
    assert e.shape == (3, 384) and e.dtype == np.float32
    assert np.allclose(np.linalg.norm(e, axis=1), 1.0, atol=1e-4)
    assert e[0] @ e[1] > e[0] @ e[2] + 0.2
    assert np.allclose(embedder.encode_one("Take a deep breath in."), e[0], atol=1e-5)


def test_committed_head_labels_the_guideline_examples(embedder):
    b = EmbeddedBackend(Head.load(DEFAULT_HEAD), embedder=embedder)
    preds = [b.classify(t) for t, _ in GUIDELINE_EXAMPLES]
    assert all(p.label in LABELS and 0.0 <= p.confidence <= 1.0 and p.backend == "embedded" for p in preds)
    right = sum(p.label == gold for p, (_, gold) in zip(preds, GUIDELINE_EXAMPLES))
    assert right >= len(GUIDELINE_EXAMPLES) - 1, [(t, p.label) for p, (t, _) in zip(preds, GUIDELINE_EXAMPLES)]


def test_fit_separates_separable_data():
    rng = np.random.default_rng(0)
    centres = np.eye(3, 8) * 4
    y = np.repeat(np.arange(3), 30)
    x = (centres[y] + rng.normal(0, 0.5, (90, 8))).astype(np.float32)
    W, b = fit(x, y, epochs=300)
    assert (np.argmax(x @ W + b, axis=1) == y).mean() == 1.0


def test_train_save_load_and_classify(tmp_path, embedder):
    rows = [(t, lab) for t, lab in GUIDELINE_EXAMPLES] * 2
    head = train(rows, embedder=embedder, epochs=200)
    assert head.W.shape == (384 + rules.N_FEATURES, 3) and head.info["n"] == len(rows)
    path = tmp_path / "head.npz"
    head.save(path)
    again = Head.load(path)
    assert np.array_equal(again.W, head.W) and again.info["train_sha"] == head.info["train_sha"]
    b = EmbeddedBackend(again, embedder=embedder)
    assert b.classify("May I take a look at that rash?").label == "CONSENT"
    assert b.model.endswith(head.info["train_sha"][:10])


def test_bad_head_files_are_one_line_errors(tmp_path):
    with pytest.raises(HeadError, match="do not exist"):
        Head.load(tmp_path / "none.npz")
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    with pytest.raises(HeadError, match="not a gsd head"):
        Head.load(tmp_path / "bad.npz")


def test_train_command_writes_weights_the_backend_can_use(tmp_path, embedder):
    from services.gsd.cli import _train

    tsv = tmp_path / "small.tsv"
    tsv.write_text("text\tlabel\n" + "".join(f"{t}\t{lab}\n" for t, lab in GUIDELINE_EXAMPLES))
    out = tmp_path / "w.npz"
    assert _train(argparse.Namespace(input=str(tsv), out=str(out), l2=1e-3, epochs=100)) == 0
    settings = Settings(head_path=out)
    assert Head.load(settings.head_path).info["n"] == len(GUIDELINE_EXAMPLES)
