"""The second-labeller agreement check: file format, the comparisons, the committed file."""

from __future__ import annotations

import pytest

from services.gsd.agreement import AGREEMENT, AgreementError, compare, read_agreement
from services.gsd.corpus import read_refs

HEAD = "file\tid\tset\tlabeller\tlabel\n"


def write(tmp_path, body: str):
    p = tmp_path / "agree.tsv"
    p.write_text(HEAD + body, encoding="utf-8")
    return p


def test_reads_sets_and_labellers(tmp_path):
    p = write(
        tmp_path,
        "a.txt\tc/1.s1\ttest\tA\tCONSENT\na.txt\tc/1.s1\ttest\tB\tNEITHER\na.txt\tc/2.s1\ttest\tA\tINSTRUCTION\n",
    )
    assert read_agreement(p) == {
        "test": {
            "A": {("a.txt", "c/1.s1"): "CONSENT", ("a.txt", "c/2.s1"): "INSTRUCTION"},
            "B": {("a.txt", "c/1.s1"): "NEITHER"},
        }
    }


@pytest.mark.parametrize(
    "body, words",
    [
        ("a.txt\tc/1.s1\ttest\tA\tMAYBE\n", "label in"),
        ("a.txt\tc/1.s1\ttest\tA\n", "columns"),
        ("a.txt\tc/1.s1\ttest\tA\tNEITHER\na.txt\tc/1.s1\ttest\tA\tCONSENT\n", "labelled twice"),
    ],
)
def test_a_malformed_row_is_one_line_naming_its_line(tmp_path, body, words):
    with pytest.raises(AgreementError) as err:
        read_agreement(write(tmp_path, body))
    msg = str(err.value)
    assert words in msg and (":2:" in msg or ":3:" in msg) and "\n" not in msg


def test_a_wrong_header_or_missing_file_is_refused(tmp_path):
    p = tmp_path / "x.tsv"
    p.write_text("text\tlabel\n", encoding="utf-8")
    with pytest.raises(AgreementError, match="header"):
        read_agreement(p)
    with pytest.raises(AgreementError, match="does not exist"):
        read_agreement(tmp_path / "none.tsv")


def test_compare_counts_each_pairs_disagreements_and_the_unanimous_subset():
    k = [("f", str(i)) for i in range(6)]
    refs = dict(zip(k, ["CONSENT", "INSTRUCTION", "NEITHER", "NEITHER", "INSTRUCTION", "NEITHER"]))
    a = dict(refs)
    b = {**refs, k[0]: "NEITHER"}  # B differs from both on one sentence
    system = {**refs, k[1]: "NEITHER", k[0]: "NEITHER"}
    rows = {r["pair"]: r for r in compare(refs, {"A": a, "B": b}, system)}
    assert rows["A vs reference"]["disagree"] == 0 and rows["A vs reference"]["weighted_f1"] == 1.0
    assert rows["B vs reference"]["disagree"] == 1 and rows["B vs A"]["disagree"] == 1
    assert rows["system vs reference"]["disagree"] == 2 and rows["system vs B"]["disagree"] == 1
    # sentence 0 is not unanimous (B differs), so only sentence 1 counts against the system there
    assert rows["system vs unanimous"]["n"] == 5 and rows["system vs unanimous"]["disagree"] == 1
    assert rows["system vs reference"]["ci95"]["weighted_f1"][0] <= rows["system vs reference"]["weighted_f1"]


def test_compare_without_the_system_scores_labellers_only():
    refs = {("f", "1"): "NEITHER"}
    rows = compare(refs, {"A": {("f", "1"): "NEITHER"}})
    assert [r["pair"] for r in rows] == ["A vs reference"]
    with pytest.raises(AgreementError, match="in common"):
        compare(refs, {"A": {("f", "2"): "NEITHER"}})


def test_a_tie_breaker_counts_only_where_it_labelled():
    k = [("f", str(i)) for i in range(3)]
    refs = dict(zip(k, ["NEITHER", "NEITHER", "INSTRUCTION"]))
    a = {k[0]: "NEITHER", k[1]: "INSTRUCTION", k[2]: "INSTRUCTION"}
    b = {k[1]: "INSTRUCTION"}  # labelled only where A and the reference split
    rows = {r["pair"]: r for r in compare(refs, {"A": a, "B": b}, dict(refs))}
    assert rows["B vs A"]["n"] == 1 and rows["B vs A"]["disagree"] == 0
    assert rows["system vs unanimous"]["n"] == 2  # k[1] is not unanimous, k[0] and k[2] are


def test_the_committed_relabellings_cover_the_held_out_splits_twice():
    sets = read_agreement(AGREEMENT)
    refs = {(f, i): split for split in ("test", "test2") for f, i, _ in read_refs(drawn=split)}
    everything = {(f, i) for f, i, _ in read_refs()}
    assert {"test", "test2"} <= sets.keys()
    for name, labellers in sets.items():
        assert all(set(lab) <= everything for lab in labellers.values()), f"{name}: every sentence is an eval reference"
    for name in ("test", "test2"):
        assert len(sets[name]) >= 2
        for lab in sets[name].values():
            assert set(lab) == {k for k, s in refs.items() if s == name}, f"{name}: the whole split"
