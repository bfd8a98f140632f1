"""Training: a short fine-tune on a few sentences, its int8 ONNX export (which must
answer as the torch network does), calibration and the bundle the service loads.
Needs the training extra (torch, transformers, onnx), which deploy/test.sh installs."""

from __future__ import annotations

import argparse

import numpy as np
import pytest

from common.cliargs import UsageError
from services.gsd.corpus import Example
from services.gsd.embedded import EmbeddedBackend
from services.gsd.model import Bundle, OnnxClassifier
from tests.gsd.test_embedded import GUIDELINE_EXAMPLES

pytestmark = pytest.mark.slow


MINI = "minilm-l6"  # the small encoder keeps these fine-tunes short; the recipe's is mpnet-base


def examples(n_copies: int = 3) -> list[Example]:
    return [
        Example(t, lab, f"written/g{i % 4}", "written", "") for i, (t, lab) in enumerate(GUIDELINE_EXAMPLES)
    ] * n_copies


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    from services.gsd.finetune import TrainConfig, fit

    cfg = TrainConfig(epochs=2, batch_size=8, lr=1e-4, use_context=True, encoder=MINI, seed=3)
    return fit(examples(), cfg, progress=False), cfg


def test_fine_tuning_learns_and_the_int8_export_answers_as_torch_does(trained, tmp_path):
    from services.gsd.finetune import export_onnx, torch_logits

    net, cfg = trained
    ex = examples(1)
    t = torch_logits(net, ex, use_context=True)
    assert (t.argmax(1) == [["CONSENT", "INSTRUCTION", "NEITHER"].index(e.label) for e in ex]).mean() >= 0.8
    fp32 = OnnxClassifier(export_onnx(net, tmp_path / "fp32.onnx", quantize=False), use_context=True)
    assert np.abs(fp32.logits([e.text for e in ex], [e.context for e in ex]) - t).max() < 1e-3
    int8_path = export_onnx(net, tmp_path / "int8.onnx")
    assert int8_path.stat().st_size < (tmp_path / "fp32.onnx").stat().st_size / 3
    q = OnnxClassifier(int8_path, use_context=True).logits([e.text for e in ex], [e.context for e in ex])
    assert (q.argmax(1) == t.argmax(1)).mean() >= 0.9


def test_training_is_reproducible_for_a_seed(trained):
    from services.gsd.finetune import fit, torch_logits

    net, cfg = trained
    again = fit(examples(), cfg, progress=False)
    ex = examples(1)
    assert np.allclose(torch_logits(net, ex, True), torch_logits(again, ex, True), atol=1e-4)


def test_a_trained_bundle_is_calibrated_carded_and_served(tmp_path, monkeypatch):
    from services.gsd import train as T
    from services.gsd.finetune import TrainConfig

    cfg = TrainConfig(epochs=1, batch_size=8, encoder=MINI, seed=1)
    ex = examples(2)
    bundle = T.train_bundle(ex, ex[:21], cfg, tmp_path / "m", progress=False)
    loaded = Bundle.load(tmp_path / "m")
    assert loaded.temperature == bundle.temperature > 0 and 0 < loaded.threshold < 1
    assert loaded.record["validation"]["n"] == 21 and loaded.record["train"]["n"] == len(ex)
    assert len(loaded.record["validation"]["coverage"]) == 21
    card = T.write_card(loaded).read_text()
    assert "validation" in card and loaded.model_id in card
    p = EmbeddedBackend(loaded).classify("Lie back on the couch.")
    assert p.label in ("CONSENT", "INSTRUCTION", "NEITHER") and p.model == loaded.model_id
    with pytest.raises(ValueError, match="validation"):
        T.train_bundle(ex, [], cfg, tmp_path / "n", progress=False)


def test_train_command_refuses_bad_options_in_one_line(tmp_path):
    from services.gsd.cli import _train

    ns = dict(
        out=str(tmp_path / "m"),
        epochs=1,
        lr=5e-5,
        seed=0,
        context=False,
        encoder=MINI,
        real_weight=1.0,
        add=[],
        threads=2,
        transcripts=str(tmp_path),
        no_progress=True,
    )
    with pytest.raises(UsageError, match="--epochs"):
        _train(argparse.Namespace(**{**ns, "epochs": 0}))
    with pytest.raises(UsageError, match="does not exist"):
        _train(argparse.Namespace(**ns))  # no transcripts there


def test_report_scores_a_bundle_again_as_the_references_stand(tmp_path, monkeypatch):
    from services.gsd import train as T
    from services.gsd.cli import _report
    from services.gsd.finetune import TrainConfig

    ex = examples(2)
    bundle = T.train_bundle(
        ex, ex[:21], TrainConfig(epochs=1, batch_size=8, encoder=MINI, seed=1), tmp_path / "m", progress=False
    )
    frozen = [Example(e.text, "NEITHER", "aci_bench/c1", "aci_bench") for e in ex[:12]]  # references changed
    monkeypatch.setattr(T.corpus, "transcript_examples", lambda _t: frozen)
    monkeypatch.setattr(T.corpus, "frozen_split", lambda es: ([], list(es)))
    monkeypatch.setattr(T.corpus, "written_examples", lambda _f: ex[:6])
    score = T.report(bundle, tmp_path, threads=1)
    loaded = Bundle.load(tmp_path / "m")
    assert loaded.record["frozen_test"]["score"]["n"] == 12 == score["n"]
    assert score["counts"] == {"CONSENT": 0, "INSTRUCTION": 0, "NEITHER": 12}
    assert loaded.record["written_heldout"]["score"]["n"] == 6
    assert loaded.temperature == bundle.temperature and loaded.threshold == bundle.threshold  # chooses nothing
    assert "frozen test (1 conversations" in (tmp_path / "m" / "MODEL_CARD.md").read_text()
    assert (tmp_path / "m" / "confusion_frozen.png").stat().st_size > 0
    with pytest.raises(UsageError, match="no model.json"):
        _report(argparse.Namespace(model=str(tmp_path / "none"), threads=1, transcripts=str(tmp_path)))
