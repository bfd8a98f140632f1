"""The committed data: the held-out written sets and the few-shot examples share no
8-word run with the transcripts (so they measure phrasing the transcripts do not hold),
no gsd file carries a transcript sentence's opening, and the held-out written sets stay
out of training."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from services.gsd import corpus, prompt
from services.gsd.tsv import read_labelled

GSD = Path(__file__).parents[2] / "services" / "gsd"
needs_transcripts = pytest.mark.skipif(not corpus.TRANSCRIPTS.is_dir(), reason="shared transcripts not mounted")


def letter_words(text: str) -> list[str]:
    """Letters only, as the project's before-stop scan reads text ("i'm" is two words)."""
    return re.sub(r"[^a-z ]", " ", text.lower()).split()


def tokens(text: str) -> list[str]:
    """Words with digits and clitics kept ("i'm", "don't" and "n't" re-attached)."""
    return re.findall(r"[a-z0-9']+", text.lower().replace(" '", "'").replace(" n't", "n't"))


def eight_grams(text: str) -> set[tuple[str, ...]]:
    w = tokens(text)
    return {tuple(w[i : i + 8]) for i in range(len(w) - 7)}


def transcript_lines() -> list[str]:
    return [
        line.partition("\t")[2]
        for p in sorted(corpus.TRANSCRIPTS.glob("*_sentences.txt"))
        for line in p.read_text(encoding="utf-8").splitlines()
    ]


@needs_transcripts
def test_heldout_sets_and_prompt_share_no_eight_word_run_with_the_transcripts():
    grams: set = set()
    for line in transcript_lines():
        grams |= eight_grams(line)
    ours = [e.text for e in corpus.written_examples(corpus.WRITTEN_HELDOUT)] + [t for t, _, _ in prompt.EXAMPLES]
    leaks = [t for t in ours if eight_grams(t) & grams]
    assert not leaks, leaks[:5]


@needs_transcripts
def test_no_committed_gsd_file_carries_a_transcript_opening():
    """The before-stop scan's rule, over whole files (words run on across lines)."""
    openings = {tuple(w[:8]) for w in map(letter_words, transcript_lines()) if len(w) >= 8}
    files = [
        *sorted(GSD.glob("*.py")),
        *sorted(GSD.glob("data/**/*.tsv")),
        *sorted(GSD.glob("data/**/*.md")),
        *sorted(GSD.glob("data/**/*.json")),
        GSD / "README.md",
    ]
    for f in files:
        w = letter_words(f.read_text(encoding="utf-8", errors="ignore"))
        hits = {" ".join(w[i : i + 8]) for i in range(len(w) - 7) if tuple(w[i : i + 8]) in openings}
        assert not hits, (f.name, sorted(hits)[:3])


def test_heldout_written_sentences_stay_out_of_training():
    held = [read_labelled(f) for f in sorted(corpus.WRITTEN_HELDOUT.glob("*.tsv"))]
    assert len(held) >= 2 and all(len(rows) >= 200 for rows in held)

    def words(t: str) -> str:
        return " ".join(re.sub(r"[^a-z0-9' ]", " ", t.lower()).split())

    train = {words(e.text) for e in corpus.written_examples()}
    seen = [t for rows in held for t, _, _ in rows if words(t) in train]
    assert not seen, seen[:3]
