"""Pure parts of scoring: the metrics, their bootstrap intervals, the gesture decision,
and the labelled TSV reader."""

from __future__ import annotations

import pytest

from services.gsd.calibrate import gesture_f1
from services.gsd.evaluate import bootstrap_ci, metrics
from services.gsd.tsv import TsvError, read_labelled, write_labelled


def test_metrics_by_hand():
    gold = ["CONSENT", "CONSENT", "INSTRUCTION", "NEITHER", "NEITHER", "NEITHER"]
    pred = ["CONSENT", "UNKNOWN", "INSTRUCTION", "NEITHER", "INSTRUCTION", "NEITHER"]
    m = metrics(gold, pred)
    assert m["n"] == 6 and m["unknown"] == 1
    assert m["accuracy"] == pytest.approx(4 / 6)
    assert m["confusion"]["CONSENT"] == {"CONSENT": 1, "INSTRUCTION": 0, "NEITHER": 0, "UNKNOWN": 1}
    pc = m["per_class"]
    assert pc["CONSENT"]["recall"] == 0.5 and pc["CONSENT"]["precision"] == 1.0
    assert pc["INSTRUCTION"]["precision"] == 0.5 and pc["INSTRUCTION"]["recall"] == 1.0
    assert pc["NEITHER"]["f1"] == pytest.approx(0.8)
    f1s = [2 / 3, 2 / 3, 0.8]
    assert m["macro_f1"] == pytest.approx(sum(f1s) / 3)
    assert m["weighted_f1"] == pytest.approx((2 * f1s[0] + f1s[1] + 3 * f1s[2]) / 6)
    assert m["weighted_recall"] == pytest.approx(m["accuracy"])


def test_bootstrap_interval_holds_the_score_and_narrows_with_more_sentences():
    gold = ["NEITHER"] * 40 + ["INSTRUCTION"] * 8 + ["CONSENT"] * 2
    pred = ["NEITHER"] * 38 + ["INSTRUCTION"] * 2 + ["INSTRUCTION"] * 6 + ["NEITHER"] * 2 + ["CONSENT", "NEITHER"]
    m = metrics(gold, pred)
    ci = bootstrap_ci(gold, pred)
    for k in ("weighted_f1", "macro_f1"):
        lo, hi = ci[k]
        assert lo <= m[k] <= hi and hi - lo > 0.02
    assert bootstrap_ci(gold, pred) == ci  # deterministic
    big = bootstrap_ci(gold * 10, pred * 10)
    assert big["macro_f1"][1] - big["macro_f1"][0] < (ci["macro_f1"][1] - ci["macro_f1"][0]) / 2
    assert bootstrap_ci(gold, gold) == {"weighted_f1": [1.0, 1.0], "macro_f1": [1.0, 1.0], "gesture_f1": [1.0, 1.0]}
    # an off-label answer is never right
    assert bootstrap_ci(["NEITHER"] * 5, ["UNKNOWN"] * 5)["weighted_f1"] == [0.0, 0.0]


def test_tsv_errors_name_the_file_and_row(tmp_path):
    p = tmp_path / "x.tsv"
    p.write_text("text\tlabel\nLie down.\tINSTRUCTION\nHello\tGREETING\n")
    with pytest.raises(TsvError, match=r"x.tsv:3: label 'GREETING'"):
        read_labelled(p)
    p.write_text("sentence,label\n")
    with pytest.raises(TsvError, match="header"):
        read_labelled(p)
    with pytest.raises(TsvError, match="does not exist"):
        read_labelled(tmp_path / "missing.tsv")
    p.write_text("text\tlabel\nlie down\tinstruction\n\n")
    assert read_labelled(p) == [("lie down", "INSTRUCTION", "")]


def test_tsv_context_column_is_optional_and_round_trips(tmp_path):
    p = tmp_path / "x.tsv"
    rows = [("the other one too", "INSTRUCTION", "lift this arm for me"), ("hello", "NEITHER", "")]
    write_labelled(p, rows)
    assert read_labelled(p) == rows


def test_gesture_decision_counts_consent_and_instruction_as_one_and_unknown_as_neither():
    gold = ["CONSENT", "INSTRUCTION", "NEITHER", "NEITHER", "INSTRUCTION"]
    pred = ["INSTRUCTION", "INSTRUCTION", "CONSENT", "NEITHER", "UNKNOWN"]
    g = gesture_f1(gold, pred)
    assert g["precision"] == pytest.approx(2 / 3) and g["recall"] == pytest.approx(2 / 3)
    assert metrics(gold, pred)["gesture"] == g
    lo, hi = bootstrap_ci(gold, pred)["gesture_f1"]
    assert lo <= g["f1"] <= hi
