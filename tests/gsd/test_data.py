"""The committed data: our own training set (no 8-word run shared with the transcripts),
the few-shot examples (likewise) and the evaluation references (resolvable)."""
from __future__ import annotations

import re
from collections import Counter
from pathlib import Path

import pytest

from services.gsd import prompt
from services.gsd.evalset import PARTS, REFS, TRANSCRIPTS, letter_words, materialise, read_refs, tokens, transcript_runs
from services.gsd.trainset import build
from services.gsd.tsv import read_labelled

TRAIN = Path(__file__).parents[2] / "services" / "gsd" / "data" / "train.tsv"
HELDOUT = Path(__file__).parents[2] / "services" / "gsd" / "data" / "heldout"
WRITTEN = HELDOUT.parent / "written"
needs_transcripts = pytest.mark.skipif(not TRANSCRIPTS.is_dir(), reason="shared transcripts not mounted")


def eight_grams(text: str) -> set[tuple[str, ...]]:
    w = tokens(text)
    return {tuple(w[i:i + 8]) for i in range(len(w) - 7)}


@pytest.fixture(scope="module")
def transcript_grams() -> set:
    grams: set = set()
    for p in TRANSCRIPTS.glob("*_sentences.txt"):
        for line in p.read_text(encoding="utf-8").splitlines():
            grams |= eight_grams(line.partition("\t")[2])
    return grams


@needs_transcripts
def test_committed_train_set_is_what_the_builder_makes():
    """make-trainset builds with the transcripts' runs to avoid, so the check needs them too."""
    rows = read_labelled(TRAIN)
    assert rows == [(" ".join(t.split()), lab) for t, lab in build(avoid=transcript_runs())]
    counts = Counter(lab for _, lab in rows)
    assert len(rows) >= 2000 and min(counts.values()) >= 500


@needs_transcripts
def test_training_and_prompt_share_no_eight_word_run_with_the_transcripts(transcript_grams):
    ours = [t for t, _ in read_labelled(TRAIN)] + [t for t, _, _ in prompt.EXAMPLES]
    leaks = [t for t in ours if eight_grams(t) & transcript_grams]
    assert not leaks, leaks[:5]


def test_eval_refs_are_references_only():
    refs = read_refs()
    assert len(refs) >= 300
    counts = Counter(lab for _, _, lab in refs)
    assert counts["CONSENT"] >= 30 and counts["INSTRUCTION"] >= 100
    assert sum(len(read_refs(split=s)) for s in PARTS) == len(refs)
    assert len(read_refs(split="test")) == 227 and len(read_refs(split="test2")) == 300  # held-out halves stay put
    assert all(len(r) == 3 and "\t" not in r[1] for r in refs)
    assert "text" not in REFS.read_text().splitlines()[0]


@needs_transcripts
def test_eval_set_materialises_from_the_transcripts():
    rows = materialise()
    assert len(rows) == len(read_refs()) and all(t for t, _ in rows)


@needs_transcripts
def test_no_committed_gsd_file_carries_a_transcript_opening():
    """The before-stop scan's rule, over whole files (words run on across lines): no
    transcript sentence's first eight words appear anywhere in what the classifier learns from."""
    openings = set()
    for p in TRANSCRIPTS.glob("*_sentences.txt"):
        for line in p.read_text(encoding="utf-8").splitlines():
            w = letter_words(line.partition("\t")[2])
            if len(w) >= 8:
                openings.add(tuple(w[:8]))
    gsd = Path(__file__).parents[2] / "services" / "gsd"
    for f in [TRAIN, *sorted(gsd.glob("*.py")), *sorted((gsd / "data" / "written").glob("*.tsv")),
              *sorted(HELDOUT.glob("*.tsv"))]:
        w = letter_words(f.read_text(encoding="utf-8", errors="ignore"))
        hits = {" ".join(w[i:i + 8]) for i in range(len(w) - 7) if tuple(w[i:i + 8]) in openings}
        assert not hits, (f.name, sorted(hits)[:3])


def test_heldout_written_sentences_stay_out_of_training():
    """The held-out written sets measure phrasing no training row and no rules revision saw."""
    held = [read_labelled(f) for f in sorted(HELDOUT.glob("*.tsv"))]
    assert len(held) >= 2 and all(len(rows) >= 200 for rows in held)
    words = lambda t: " ".join(re.sub(r"[^a-z0-9' ]", " ", t.lower()).split())  # as spoken-ified rows read
    train = {words(t) for t, _ in read_labelled(TRAIN)} | {words(t) for f in WRITTEN.glob("*.tsv") for t, _ in read_labelled(f)}
    seen = [t for rows in held for t, _ in rows if words(t) in train]
    assert not seen, seen[:3]
