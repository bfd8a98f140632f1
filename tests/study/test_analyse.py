"""The analysis finds a known effect, finds none where there is none, and leaves out
those who fail the attention checks."""

import json

import pytest

from apps.study.analyse import run
from tests.study.synth import answer, fake_study


def test_known_effect_is_found_with_its_size(tmp_path):
    fake_study(tmp_path, sentences=8, participants=26)
    answer(tmp_path, {"humanlike": 1.0, "appropriate": 0.0}, seed=3)
    res, out = run(tmp_path)
    hl, ap = res["questions"]["humanlike"], res["questions"]["appropriate"]
    assert hl["n"] == 26 and hl["alternative"] == "greater" and ap["alternative"] == "two-sided"
    assert hl["p"] < 0.001 and hl["wilcoxon_p"] < 0.001
    lo, hi = hl["diff_ci95"]
    assert lo < 1.0 < hi and lo > 0.4  # the interval holds the true effect, and excludes 0
    assert ap["p"] > 0.05 and ap["diff_ci95"][0] < 0 < ap["diff_ci95"][1]
    text = (out / "report.md").read_text()
    assert "one-tailed, mimic > sgen" in text and "two-tailed" in text and "Wilcoxon" in text
    assert (out / "boxplots.png").stat().st_size > 5000
    assert json.loads((out / "results.json").read_text())["participants"]["kept"] == 26


def test_no_effect_is_no_finding(tmp_path):
    fake_study(tmp_path, sentences=8, participants=26)
    answer(tmp_path, {"humanlike": 0.0, "appropriate": 0.0}, seed=5)
    res, _ = run(tmp_path)
    for q in ("humanlike", "appropriate"):
        r = res["questions"][q]
        assert r["p"] > 0.05 and r["wilcoxon_p"] > 0.05
        assert r["diff_ci95"][0] < 0 < r["diff_ci95"][1]


def test_one_tailed_test_ignores_the_other_direction(tmp_path):
    fake_study(tmp_path, sentences=8, participants=26)
    answer(tmp_path, {"humanlike": -1.0, "appropriate": -1.0}, seed=3)
    res, _ = run(tmp_path)
    assert res["questions"]["humanlike"]["p"] > 0.99  # mimic worse: no support for mimic > sgen
    assert res["questions"]["appropriate"]["p"] < 0.001  # two-tailed sees it


def test_attention_check_failures_are_left_out(tmp_path):
    fake_study(tmp_path, sentences=6, participants=12, checks=2)
    answer(tmp_path, {"humanlike": 1.0, "appropriate": 1.0}, seed=2, cheaters=("P002", "P007"))
    res, out = run(tmp_path)
    assert set(res["excluded"]) == {"P002", "P007"}
    assert res["questions"]["humanlike"]["n"] == 10
    assert "P002: failed" in (out / "report.md").read_text()
    res2, _ = run(tmp_path, max_failed=4)
    assert res2["questions"]["humanlike"]["n"] == 12


def test_malformed_answers_are_named_and_skipped(tmp_path):
    fake_study(tmp_path, sentences=4, participants=6)
    answer(tmp_path, {"humanlike": 1.0, "appropriate": 0.0}, seed=1)
    with (tmp_path / "answers.csv").open("a") as fh:
        fh.write("t,P001,0,humanlike,zero,abc.mp4,7\n")  # trial not an integer
        fh.write("t,P001,0\n")  # cut short
        fh.write("t,P001,0,humanlike,1,ffffffffffff.mp4,7\n")  # no such clip
    res, out = run(tmp_path)
    probs = res["problems"]
    assert len(probs) == 3 and all("\n" not in p for p in probs)
    assert any("ffffffffffff.mp4" in p for p in probs) and any("line" in p for p in probs)
    assert res["questions"]["humanlike"]["n"] == 6


def test_cli_analyse_without_answers_is_one_line(tmp_path, capsys):
    from apps.cli import main

    fake_study(tmp_path, sentences=2, participants=2)
    assert main(["study", "analyse", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "answers.csv" in err and "\n" not in err


@pytest.mark.parametrize("effect", [0.8])
def test_cli_analyse_prints_the_tests(tmp_path, capsys, effect):
    from apps.cli import main

    fake_study(tmp_path, sentences=6, participants=20)
    answer(tmp_path, {"humanlike": effect, "appropriate": 0.0}, seed=4)
    assert main(["study", "analyse", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "humanlike: n=20" in out and "report:" in out
