"""The evaluation set: hand-made labels for a stratified sample of the shared
transcripts (annotation-guidelines.md), committed only as references
(data/eval_refs.tsv: file, sentence id, label). The text is read from the
transcripts at run time, so no transcript sentence is ever committed."""
from __future__ import annotations

import re
from pathlib import Path

from common.paths import shared_data
from services.gsd.backend import LABELS
from services.gsd.tsv import read_table

REFS = Path(__file__).parent / "data" / "eval_refs.tsv"
TRANSCRIPTS = shared_data("transcripts")


class EvalSetError(ValueError):
    """Missing transcripts or a reference that no longer resolves; one line."""


#: dev: error analysis while building; test: held out, only ever scored; random: a uniform random
#: sample of sentences of 4-40 words at the corpora's real class balance (seen while building, like dev);
#: dev2: 300 more, drawn after rules v4 (permission-looking, directive-looking, rest) and labelled blind;
#: dev3: 300 drawn after v5 by what v5 said (110 INSTRUCTION, 50 CONSENT, 140 NEITHER with "you"), labelled blind;
#: dev4: 296 drawn after v6 (200 it called NEITHER that look directive, 70 INSTRUCTION, 26 CONSENT), labelled blind;
#: dev5: 201 drawn after v8 from permission- and offer-looking sentences, labelled blind;
#: test2: 300 drawn after v9 by keywords only (80 permission-looking, 120 directive-looking, 100 rest), labelled
#: blind, held out like test: only ever scored; dev6: 300 drawn after test2 the same way (100 + 200), labelled blind;
#: dev7: 300 drawn after v10 where the rules and a MiniLM-only head disagree, labelled blind; dev8: 300 drawn the
#: same way after v11 (plus 40 of v11's INSTRUCTION answers), labelled blind; dev9: 300 drawn after v12 (120 like dev7,
#: 165 of its INSTRUCTION and 15 of its CONSENT answers), labelled blind; dev10: 300 drawn after v13 by keywords only
#: (90 permission-looking, 210 directive-looking), labelled blind; dev11: 300 drawn after v14 (150 like dev7, 150 by
#: directive-looking keywords), labelled blind; dev12: 300 drawn after v15 by directive-looking keywords, labelled blind;
#: dev13: 300 drawn after v16 (150 like dev7, 150 of its NEITHER answers with directive-looking keywords), labelled blind;
#: test3: 500 drawn after v17 uniformly from the sentences of 4-40 words that no other split or pair holds, labelled
#: blind, held out: only ever scored. The earlier splits drew most directions, so it is nearly all NEITHER: a check of
#: false alarms on everyday consultation speech, not a sample at the corpora's balance; dev14: 300 drawn after v18
#: from its NEITHER answers (200 with directive-looking, 100 with permission-looking keywords), labelled blind;
#: dev15: all 272 sentences that rules v19 called INSTRUCTION and no other split or pair held (it called none CONSENT),
#: labelled blind: a census of its remaining positive answers, to check their precision; dev16: 250 of v20's NEITHER
#: answers nearest (MiniLM cosine, at most 3 per seed) to the labelled directions and requests it still misses, labelled blind;
#: dev17: all 295 sentences no other split or pair held that a MiniLM fine-tuned on our own sentences (benchmarks/gsd_finetune.py)
#: called CONSENT or INSTRUCTION and rules v24 NEITHER, labelled blind: where the rules miss on unlabelled real speech;
#: dev18: the next 247 by the same model, the sentences left that it gave at least 0.3 of CONSENT or INSTRUCTION, labelled blind;
#: dev19: 300 drawn after v29 from the sentences no other split or pair held, by keywords only (200 directive-looking, 60
#: permission-looking, 40 of the rest), labelled blind: what a keyword draw still finds once the earlier splits took the rest;
#: dev20: the 150 sentences no other split or pair held that a second fine-tuned MiniLM (two epochs, another seed) gave
#: the most CONSENT + INSTRUCTION, rules v30 all NEITHER, labelled blind; dev21: the next 150 by a third such model (one
#: epoch, a third seed), rules v32 all NEITHER, labelled blind; dev22: the next 150 by a fourth (one epoch, a fourth seed),
#: rules v33 all NEITHER, labelled blind; dev23: the next 150 by a fifth (one epoch, a fifth seed), rules v34 all
#: NEITHER, labelled blind (5 INSTRUCTION: the finders have found what they can)
PARTS = ("dev", "test", "random", "dev2", "dev3", "dev4", "dev5", "test2", "dev6", "dev7", "dev8", "dev9", "dev10", "dev11",
         "dev12", "dev13", "test3", "dev14", "dev15", "dev16", "dev17", "dev18", "dev19", "dev20", "dev21", "dev22", "dev23")
SPLITS = PARTS + ("all",)


def read_refs(path: str | Path = REFS, split: str = "all") -> list[tuple[str, str, str]]:
    """(file, id, label) of the references in ``split`` (one of SPLITS)."""
    if split not in SPLITS:
        raise EvalSetError(f"split {split!r} is not one of {', '.join(SPLITS)}")
    path = Path(path)
    out = []
    for i, row in enumerate(read_table(path, ["file", "id", "label", "split"], EvalSetError), start=2):
        if len(row) != 4 or row[2] not in LABELS or row[3] not in PARTS:
            raise EvalSetError(f"{path}:{i}: need file<TAB>id<TAB>{'|'.join(LABELS)}<TAB>{'|'.join(PARTS)}")
        if split in ("all", row[3]):
            out.append((row[0], row[1], row[2]))
    return out


def materialise(transcripts: str | Path = TRANSCRIPTS, refs: str | Path = REFS,
                split: str = "all") -> list[tuple[str, str]]:
    """(text, label) for every reference of ``split``, in the refs file's order."""
    transcripts = Path(transcripts)
    wanted = read_refs(refs, split)
    texts: dict[tuple[str, str], str] = {}
    for name in sorted({f for f, _, _ in wanted}):
        p = transcripts / name
        try:
            lines = p.read_text(encoding="utf-8").splitlines()
        except FileNotFoundError:
            raise EvalSetError(f"transcript {p} does not exist (set --transcripts to the shared folder)") from None
        for line in lines:
            sid, _, text = line.partition("\t")
            texts[(name, sid)] = " ".join(text.split())
    out = []
    for f, sid, label in wanted:
        if (f, sid) not in texts:
            raise EvalSetError(f"{f}: sentence {sid} not found: the transcripts changed")
        out.append((texts[(f, sid)], label))
    return out


def letter_words(text: str) -> list[str]:
    """Letters only, as the project's before-stop scan reads text ("i'm" is two words)."""
    return re.sub(r"[^a-z ]", " ", text.lower()).split()


def tokens(text: str) -> list[str]:
    """Words with digits and clitics kept ("i'm", "don't" and "n't" re-attached)."""
    return re.findall(r"[a-z0-9']+", text.lower().replace(" '", "'").replace(" n't", "n't"))


def runs(text: str, k: int = 8) -> set[tuple[str, ...]]:
    """Every ``k``-word run of ``text`` under both word splits."""
    return {tuple(w[i:i + k]) for w in (letter_words(text), tokens(text)) for i in range(len(w) - k + 1)}


def transcript_runs(transcripts: str | Path = TRANSCRIPTS, k: int = 8) -> set[tuple[str, ...]]:
    """Every ``k``-word run of every transcript sentence: what no training row may contain,
    even by chance (a generated stutter can rebuild a real phrase). Empty when the
    transcripts are not on this machine."""
    out: set[tuple[str, ...]] = set()
    for p in sorted(Path(transcripts).glob("*_sentences.txt")):
        for line in p.read_text(encoding="utf-8").splitlines():
            out |= runs(line.partition("\t")[2], k)
    return out
