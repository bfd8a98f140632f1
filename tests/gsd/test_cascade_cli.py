"""Cascade (a local model first, the Ollama server second) and the eval / eval-set commands."""

from __future__ import annotations

import argparse
import json
from typing import Any

import pytest

from common.cliargs import UsageError
from services.gsd.backend import Prediction
from services.gsd.cascade import CascadeBackend
from services.gsd.llm import OllamaBackend
from tests.conftest import free_port


class Scripted:
    """A local backend whose answers and confidences the test sets."""

    name = "local"
    model = "scripted"

    def __init__(self, answers: dict[str, tuple[str, float]]):
        self.answers = answers

    def classify(self, text: str, context: str = "") -> Prediction:
        label, conf = self.answers[text]
        return Prediction(label, conf, self.name, self.model)


LOCAL = Scripted(
    {
        "May I take a look at that rash?": ("CONSENT", 0.85),
        "Shall we get going then.": ("NEITHER", 0.7),
        "Lie back on the couch.": ("INSTRUCTION", 0.9),
    }
)


def test_confident_answers_stay_local_unsure_ones_go_to_the_llm(fake_ollama):
    llm = OllamaBackend(host=fake_ollama.host, retries=0)
    c = CascadeBackend(LOCAL, llm, threshold=0.8)
    p = c.classify("May I take a look at that rash?")  # 0.85
    assert (p.label, p.backend) == ("CONSENT", "local") and not fake_ollama.requests
    fake_ollama.answers.append("Classification: INSTRUCTION\nReasoning: x")
    q = c.classify("Shall we get going then.")  # NEITHER at 0.7 < 0.8
    assert (q.label, q.backend, q.model) == ("INSTRUCTION", "ollama", "qwen3:8b")
    fake_ollama.answers.append("Classification: WHATEVER")
    r = c.classify("Shall we get going then.")  # off-label LLM answer: keep the local one
    assert (r.label, r.backend) == ("NEITHER", "local")


def test_unreachable_llm_keeps_the_local_answer_and_is_not_retried_each_time():
    now = [0.0]
    llm = OllamaBackend(host=f"http://127.0.0.1:{free_port()}", retries=0, timeout_s=1)
    c = CascadeBackend(LOCAL, llm, threshold=0.99, recheck_s=30, clock=lambda: now[0])
    p = c.classify("Lie back on the couch.")
    assert (p.label, p.backend) == ("INSTRUCTION", "local")
    assert c._llm_down_until == 30.0


def _eval_args(**kw) -> argparse.Namespace:
    base: dict[str, Any] = dict(
        backend="embedded", plot=None, predictions=None, overrides=[], settings=None, no_progress=True
    )
    base.update(kw)
    return argparse.Namespace(**base)


def test_eval_command_writes_every_metric_and_the_plot(tmp_path, capsys):
    from services.gsd.cli import _eval

    tsv = tmp_path / "e.tsv"
    tsv.write_text(
        "text\tlabel\nMay I examine you?\tCONSENT\nCough for me.\tINSTRUCTION\n"
        "How long has it hurt?\tNEITHER\nDoes that make sense?\tNEITHER\n"
    )
    out, png = tmp_path / "r.json", tmp_path / "c.png"
    assert _eval(_eval_args(input=str(tsv), json_out=str(out), plot=str(png))) == 0
    r = json.loads(out.read_text())
    for k in (
        "n",
        "accuracy",
        "weighted_precision",
        "weighted_recall",
        "weighted_f1",
        "macro_f1",
        "per_class",
        "confusion",
        "unknown",
        "gesture",
        "ci95",
        "latency_ms_p50",
        "latency_ms_p95",
        "peak_rss_mb",
    ):
        assert k in r
    assert r["gesture"] == {"precision": 1.0, "recall": 1.0, "f1": 1.0} and r["ci95"]["gesture_f1"] == [1.0, 1.0]
    assert r["n"] == 4 and r["unknown"] == 0
    assert r["accuracy"] == 1.0 and r["confusion"]["CONSENT"] == {
        "CONSENT": 1,
        "INSTRUCTION": 0,
        "NEITHER": 0,
        "UNKNOWN": 0,
    }
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads(capsys.readouterr().out)["n"] == 4


def test_eval_command_errors_are_usage_errors(tmp_path):
    from services.gsd.cli import _eval

    with pytest.raises(UsageError, match="does not exist"):
        _eval(_eval_args(input=str(tmp_path / "none.tsv"), json_out=str(tmp_path / "r.json")))
    tsv = tmp_path / "e.tsv"
    tsv.write_text("text\tlabel\nhello\tNEITHER\n")
    with pytest.raises(UsageError, match="no model.json"):
        _eval(
            _eval_args(
                input=str(tsv),
                json_out=str(tmp_path / "r.json"),
                backend="embedded",
                overrides=[f"model_path={tmp_path}"],
            )
        )


def test_eval_with_an_unreachable_llm_exits_1_with_one_line(tmp_path, capsys):
    from services.gsd.cli import _eval

    tsv = tmp_path / "e.tsv"
    tsv.write_text("text\tlabel\nhello\tNEITHER\n")
    code = _eval(
        _eval_args(
            input=str(tsv),
            json_out=str(tmp_path / "r.json"),
            backend="ollama",
            overrides=[f"ollama_host=http://127.0.0.1:{free_port()}", "ollama_retries=0"],
        )
    )
    err = capsys.readouterr().err.strip()
    assert code == 1 and "unreachable" in err and len(err.splitlines()) == 1


def test_eval_set_command(tmp_path):
    from services.gsd.cli import _eval_set
    from services.gsd.corpus import TRANSCRIPTS, counts, frozen_split, transcript_examples
    from services.gsd.tsv import read_labelled

    if not TRANSCRIPTS.is_dir():
        pytest.skip("shared transcripts not mounted")
    out = tmp_path / "eval.tsv"
    ns = dict(out=str(out), transcripts=str(TRANSCRIPTS), corpus=None)
    assert _eval_set(argparse.Namespace(part="frozen", **ns)) == 0
    rows = read_labelled(out)
    _, frozen = frozen_split(transcript_examples())
    assert out.read_text().splitlines()[0] == "text\tlabel\tcontext" and len(rows) == len(frozen)
    assert sum(1 for _, _, c in rows if c) > 0.9 * len(rows)
    assert _eval_set(argparse.Namespace(part="all", **{**ns, "corpus": "primock57"})) == 0
    assert len(read_labelled(out)) == sum(counts(e for e in transcript_examples() if e.corpus == "primock57").values())
    with pytest.raises(UsageError, match="is not one of"):
        _eval_set(argparse.Namespace(part="all", **{**ns, "corpus": "nope"}))
    with pytest.raises(UsageError, match="does not exist"):
        _eval_set(argparse.Namespace(part="all", **{**ns, "transcripts": str(tmp_path)}))
