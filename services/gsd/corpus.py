"""The labelled sentences the classifier learns from and is judged on, and the split
protocol of ../shared/data/README.md.

Transcript sentences are committed only as references (data/eval_refs.tsv: file, id,
label, how the sentence was drawn); their text, and the sentence before each one in its
conversation (the model's ``context``), are read from the shared transcripts at run
time. Our own written sentences (data/written, data/heldout) are committed whole.

Splits keep whole conversations on one side:

- a conversation is the sentence id without its last part
  (``primock57/day1_consultation01/0001.s2`` -> ``primock57/day1_consultation01``);
- ``FROZEN_SHARE`` of the conversations of each corpus, chosen by a hash of their id,
  are the **frozen test**: never trained on, never used to choose anything, only
  reported;
- the rest is dealt into grouped folds (cross-validation) or left out one corpus at a
  time (leave-one-corpus-out).
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from common.paths import shared_data
from services.gsd.backend import LABELS
from services.gsd.tsv import read_labelled, read_table

DATA = Path(__file__).parent / "data"
REFS = DATA / "eval_refs.tsv"
WRITTEN = DATA / "written"
WRITTEN_HELDOUT = DATA / "heldout"
TRANSCRIPTS = shared_data("transcripts")
FROZEN_SHARE = 0.15
WRITTEN_CORPUS = "written"


class CorpusError(ValueError):
    """Missing transcripts or a reference that no longer resolves; one line."""


@dataclass(frozen=True)
class Example:
    text: str
    label: str
    group: str  #: the conversation (transcripts) or the file (written sets)
    corpus: str  #: aci_bench | fareez_osce | primock57 | written
    context: str = ""  #: the speaker's sentence before this one, "" at a conversation's start


def conversation(sentence_id: str) -> str:
    return sentence_id.rsplit("/", 1)[0]


def corpus_of(file_name: str) -> str:
    """``aci_bench_doctor_sentences.txt`` -> ``aci_bench``."""
    return file_name.split("_doctor_")[0]


def _unit(key: str, salt: str = "") -> float:
    """A stable number in [0, 1) for ``key``: the same on every machine and run."""
    digest = hashlib.sha256(f"{salt}{key}".encode()).digest()
    return int.from_bytes(digest[:8], "big") / 2**64


def is_frozen(group: str) -> bool:
    return _unit(group, "frozen:") < FROZEN_SHARE


def read_transcript(path: Path) -> list[tuple[str, str]]:
    """(id, text) of one ``*_sentences.txt`` file, in spoken order, whitespace normalised."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise CorpusError(f"transcript {path} does not exist (set --transcripts to the shared folder)") from None
    out = []
    for line in lines:
        sid, _, text = line.partition("\t")
        out.append((sid, " ".join(text.split())))
    return out


def read_refs(path: str | Path = REFS, drawn: str | None = None) -> list[tuple[str, str, str]]:
    """(file, id, label) of every labelled transcript sentence, or of those in one draw
    (the refs' fourth column names the batch each sentence was drawn and labelled in)."""
    path = Path(path)
    out = []
    for i, row in enumerate(read_table(path, ["file", "id", "label", "split"], CorpusError), start=2):
        if len(row) != 4 or row[2] not in LABELS:
            raise CorpusError(f"{path}:{i}: need file<TAB>id<TAB>{'|'.join(LABELS)}<TAB>how it was drawn")
        if drawn in (None, row[3]):
            out.append((row[0], row[1], row[2]))
    return out


def transcript_examples(transcripts: str | Path = TRANSCRIPTS, refs: str | Path = REFS) -> list[Example]:
    """Every referenced sentence with its text and context, in the refs file's order."""
    transcripts = Path(transcripts)
    wanted = read_refs(refs)
    found: dict[tuple[str, str], tuple[str, str]] = {}
    for name in sorted({f for f, _, _ in wanted}):
        prev_conv, prev_text = "", ""
        for sid, text in read_transcript(transcripts / name):
            conv = conversation(sid)
            found[(name, sid)] = (text, prev_text if conv == prev_conv else "")
            prev_conv, prev_text = conv, text
    out = []
    for name, sid, label in wanted:
        if (name, sid) not in found:
            raise CorpusError(f"{name}: sentence {sid} not found: the transcripts changed")
        text, context = found[(name, sid)]
        out.append(Example(text, label, conversation(sid), corpus_of(name), context))
    return out


def tsv_examples(path: str | Path) -> list[Example]:
    """A labelled TSV as one group (always on the training side), context if it has one."""
    path = Path(path)
    return [
        Example(text, label, f"{WRITTEN_CORPUS}/{path.stem}", WRITTEN_CORPUS, context)
        for text, label, context in read_labelled(path)
    ]


def written_examples(folder: str | Path = WRITTEN) -> list[Example]:
    """Our own written sentences, one group per file."""
    files = sorted(Path(folder).glob("*.tsv"))
    if not files:
        raise CorpusError(f"no written sets (*.tsv) in {folder}")
    return [e for p in files for e in tsv_examples(p)]


def frozen_split(examples: Iterable[Example]) -> tuple[list[Example], list[Example]]:
    """(open, frozen): transcript conversations by ``is_frozen``; written sets stay open."""
    open_: list[Example] = []
    frozen: list[Example] = []
    for e in examples:
        (frozen if e.corpus != WRITTEN_CORPUS and is_frozen(e.group) else open_).append(e)
    return open_, frozen


def group_folds(examples: Sequence[Example], k: int, seed: int = 0) -> list[int]:
    """Fold index per example, whole groups together. Groups are ordered by a seeded hash
    and dealt to the fold with the fewest sentences so far, so folds are balanced."""
    if k < 2:
        raise ValueError("need at least 2 folds")
    sizes: dict[str, int] = {}
    for e in examples:
        sizes[e.group] = sizes.get(e.group, 0) + 1
    load = [0] * k
    fold_of: dict[str, int] = {}
    for g in sorted(sizes, key=lambda g: _unit(g, f"fold{seed}:")):
        f = min(range(k), key=lambda i: (load[i], i))
        fold_of[g] = f
        load[f] += sizes[g]
    return [fold_of[e.group] for e in examples]


def validation_split(
    examples: Sequence[Example], share: float = 0.15, seed: int = 0
) -> tuple[list[Example], list[Example]]:
    """(train, validation) by whole transcript conversations; written sets stay in train."""
    train: list[Example] = []
    val: list[Example] = []
    for e in examples:
        held = e.corpus != WRITTEN_CORPUS and _unit(e.group, f"val{seed}:") < share
        (val if held else train).append(e)
    return train, val


def counts(examples: Iterable[Example]) -> dict[str, int]:
    out = dict.fromkeys(LABELS, 0)
    for e in examples:
        out[e.label] += 1
    return out
