"""Cascade (rules or embedded first, the Ollama server second) and the eval / eval-set commands."""
from __future__ import annotations

import argparse
import json

import pytest

from common.cli import UsageError
from services.gsd.cascade import CascadeBackend
from services.gsd.llm import OllamaBackend
from services.gsd.rules import RulesBackend
from tests.conftest import free_port


def test_confident_answers_stay_local_unsure_ones_go_to_the_llm(fake_ollama):
    llm = OllamaBackend(host=fake_ollama.host, retries=0)
    c = CascadeBackend(RulesBackend(), llm, threshold=0.8)
    p = c.classify("May I take a look at that rash?")  # rules: 0.85
    assert (p.label, p.backend) == ("CONSENT", "rules") and not fake_ollama.requests
    fake_ollama.answers.append("Classification: INSTRUCTION\nReasoning: x")
    q = c.classify("Shall we get going then.")  # rules: NEITHER at 0.7 < 0.8
    assert (q.label, q.backend, q.model) == ("INSTRUCTION", "ollama", "qwen3:8b")
    fake_ollama.answers.append("Classification: WHATEVER")
    r = c.classify("Shall we get going then.")  # off-label LLM answer: keep the local one
    assert (r.label, r.backend) == ("NEITHER", "rules")


def test_unreachable_llm_keeps_the_local_answer_and_is_not_retried_each_time():
    now = [0.0]
    llm = OllamaBackend(host=f"http://127.0.0.1:{free_port()}", retries=0, timeout_s=1)
    c = CascadeBackend(RulesBackend(), llm, threshold=0.99, recheck_s=30, clock=lambda: now[0])
    p = c.classify("Lie back on the couch.")
    assert (p.label, p.backend) == ("INSTRUCTION", "rules")
    assert c._llm_down_until == 30.0


def _eval_args(**kw) -> argparse.Namespace:
    base = dict(backend="rules", plot=None, predictions=None, overrides=[], settings=None, no_progress=True)
    base.update(kw)
    return argparse.Namespace(**base)


def test_eval_command_writes_every_metric_and_the_plot(tmp_path, capsys):
    from services.gsd.cli import _eval

    tsv = tmp_path / "e.tsv"
    tsv.write_text("text\tlabel\nMay I examine you?\tCONSENT\nCough for me.\tINSTRUCTION\n"
                   "How long has it hurt?\tNEITHER\nDoes that make sense?\tCONSENT\n")
    out, png = tmp_path / "r.json", tmp_path / "c.png"
    assert _eval(_eval_args(input=str(tsv), json_out=str(out), plot=str(png))) == 0
    r = json.loads(out.read_text())
    for k in ("n", "accuracy", "weighted_precision", "weighted_recall", "weighted_f1", "macro_f1", "per_class",
              "confusion", "unknown", "latency_ms_p50", "latency_ms_p95", "peak_rss_mb"):
        assert k in r
    assert r["n"] == 4 and r["accuracy"] == 0.75 and r["unknown"] == 0
    assert r["confusion"]["CONSENT"] == {"CONSENT": 1, "INSTRUCTION": 0, "NEITHER": 1, "UNKNOWN": 0}
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert json.loads(capsys.readouterr().out)["n"] == 4


def test_eval_command_errors_are_usage_errors(tmp_path):
    from services.gsd.cli import _eval

    with pytest.raises(UsageError, match="does not exist"):
        _eval(_eval_args(input=str(tmp_path / "none.tsv"), json_out=str(tmp_path / "r.json")))
    tsv = tmp_path / "e.tsv"
    tsv.write_text("text\tlabel\nhello\tNEITHER\n")
    with pytest.raises(UsageError, match="head weights"):
        _eval(_eval_args(input=str(tsv), json_out=str(tmp_path / "r.json"), backend="embedded",
                         overrides=[f"head_path={tmp_path / 'none.npz'}"]))


def test_eval_with_an_unreachable_llm_exits_1_with_one_line(tmp_path, capsys):
    from services.gsd.cli import _eval

    tsv = tmp_path / "e.tsv"
    tsv.write_text("text\tlabel\nhello\tNEITHER\n")
    code = _eval(_eval_args(input=str(tsv), json_out=str(tmp_path / "r.json"), backend="ollama",
                            overrides=[f"ollama_host=http://127.0.0.1:{free_port()}", "ollama_retries=0"]))
    err = capsys.readouterr().err.strip()
    assert code == 1 and "unreachable" in err and len(err.splitlines()) == 1


def test_eval_set_command(tmp_path):
    from services.gsd.cli import _eval_set
    from services.gsd.evalset import TRANSCRIPTS

    if not TRANSCRIPTS.is_dir():
        pytest.skip("shared transcripts not mounted")
    out = tmp_path / "eval.tsv"
    assert _eval_set(argparse.Namespace(out=str(out), transcripts=str(TRANSCRIPTS), split="test")) == 0
    lines = out.read_text().splitlines()
    assert lines[0] == "text\tlabel" and len(lines) > 200
    with pytest.raises(UsageError, match="does not exist"):
        _eval_set(argparse.Namespace(out=str(out), transcripts=str(tmp_path), split="all"))
