"""The labelled sentences and the split protocol: whole conversations on one side."""

from __future__ import annotations

from collections import Counter

import pytest

from services.gsd import corpus
from services.gsd.corpus import Example

needs_transcripts = pytest.mark.skipif(not corpus.TRANSCRIPTS.is_dir(), reason="shared transcripts not mounted")


def fake_examples(n_groups: int = 60) -> list[Example]:
    return [
        Example(f"sentence {g}.{i}", "NEITHER", f"primock57/conv{g:03d}", "primock57")
        for g in range(n_groups)
        for i in range(1 + g % 7)
    ]


def test_folds_keep_each_conversation_whole_and_are_balanced():
    ex = fake_examples()
    folds = corpus.group_folds(ex, 5)
    by_group: dict[str, set[int]] = {}
    for e, f in zip(ex, folds):
        by_group.setdefault(e.group, set()).add(f)
    assert all(len(s) == 1 for s in by_group.values())
    sizes = Counter(folds)
    assert set(sizes) == set(range(5)) and max(sizes.values()) - min(sizes.values()) <= 7
    assert corpus.group_folds(ex, 5) == folds  # deterministic
    assert corpus.group_folds(ex, 5, seed=1) != folds
    with pytest.raises(ValueError):
        corpus.group_folds(ex, 1)


def test_frozen_and_validation_splits_take_whole_conversations_and_leave_written_sets_in_training():
    ex = fake_examples(400) + [Example("our own", "CONSENT", "written/consent", "written")] * 20
    open_, frozen = corpus.frozen_split(ex)
    assert {e.group for e in open_}.isdisjoint({e.group for e in frozen})
    assert all(e.corpus != "written" for e in frozen)
    share = len({e.group for e in frozen}) / 400
    assert 0.10 < share < 0.20  # FROZEN_SHARE of the conversations, by hash
    train, val = corpus.validation_split(open_)
    assert {e.group for e in train}.isdisjoint({e.group for e in val})
    assert sum(e.corpus == "written" for e in train) == 20 and val


def test_context_is_the_sentence_before_in_the_same_conversation(tmp_path):
    (tmp_path / "primock57_doctor_sentences.txt").write_text(
        "primock57/a/0001.s1\tLift this arm for me.\n"
        "primock57/a/0001.s2\tYes,   the other one too.\n"
        "primock57/b/0001.s1\tHello there.\n"
    )
    refs = tmp_path / "refs.tsv"
    refs.write_text(
        "file\tid\tlabel\tsplit\n"
        "primock57_doctor_sentences.txt\tprimock57/a/0001.s2\tINSTRUCTION\tdev\n"
        "primock57_doctor_sentences.txt\tprimock57/b/0001.s1\tNEITHER\tdev\n"
    )
    ex = corpus.transcript_examples(tmp_path, refs)
    assert ex == [
        Example("Yes, the other one too.", "INSTRUCTION", "primock57/a", "primock57", "Lift this arm for me."),
        Example("Hello there.", "NEITHER", "primock57/b", "primock57", ""),
    ]
    refs.write_text("file\tid\tlabel\tsplit\nprimock57_doctor_sentences.txt\tprimock57/c/0001.s1\tNEITHER\tdev\n")
    with pytest.raises(corpus.CorpusError, match="not found"):
        corpus.transcript_examples(tmp_path, refs)
    refs.write_text("file\tid\tlabel\tsplit\nprimock57_doctor_sentences.txt\tprimock57/a/0001.s1\tMAYBE\tdev\n")
    with pytest.raises(corpus.CorpusError, match="refs.tsv:2"):
        corpus.transcript_examples(tmp_path, refs)


@needs_transcripts
def test_the_committed_references_resolve_and_the_frozen_test_holds_every_class():
    ex = corpus.transcript_examples()
    assert len(ex) == len(corpus.read_refs()) and all(e.text for e in ex)
    assert sum(1 for e in ex if e.context) > 0.9 * len(ex)
    open_, frozen = corpus.frozen_split(ex)
    counts = corpus.counts(frozen)
    assert len(frozen) > 800 and counts["CONSENT"] >= 10 and counts["INSTRUCTION"] >= 100
    assert {e.corpus for e in frozen} == {"aci_bench", "fareez_osce", "primock57"}
    assert "text" not in corpus.REFS.read_text().splitlines()[0]  # references only, never the sentences
