"""How far the references can be trusted: second and third labellings of some eval sets,
made blind (without the references, a classifier or each other), compared with the
references and with each other, and the classifier scored against each labeller.

data/agreement_refs.tsv holds ``file, id, set, labeller, label``: the transcript sentence,
which relabelled set it belongs to, who labelled it (A, B, ...) and the label. No text is
committed; every (file, id) is also in eval_refs.tsv. Pure: no model, no transcripts."""

from __future__ import annotations

from itertools import combinations
from pathlib import Path

from services.gsd.backend import LABELS
from services.gsd.evaluate import bootstrap_ci, metrics
from services.gsd.tsv import read_table

AGREEMENT = Path(__file__).parent / "data" / "agreement_refs.tsv"
HEADER = ["file", "id", "set", "labeller", "label"]

Key = tuple[str, str]


class AgreementError(ValueError):
    """A malformed agreement file; one line."""


def read_agreement(path: str | Path = AGREEMENT) -> dict[str, dict[str, dict[Key, str]]]:
    """{set: {labeller: {(file, id): label}}}."""
    path = Path(path)
    out: dict[str, dict[str, dict[Key, str]]] = {}
    for n, row in enumerate(read_table(path, HEADER, AgreementError), start=2):
        if len(row) != len(HEADER) or row[4] not in LABELS:
            raise AgreementError(f"{path}:{n}: expected {len(HEADER)} columns and a label in {', '.join(LABELS)}")
        file, sid, name, who, label = row
        labels = out.setdefault(name, {}).setdefault(who, {})
        if (file, sid) in labels:
            raise AgreementError(f"{path}:{n}: {file} {sid} labelled twice by {who} in {name}")
        labels[(file, sid)] = label
    return out


def _score(name: str, gold: dict[Key, str], other: dict[Key, str]) -> dict:
    keys = sorted(gold.keys() & other.keys())
    if not keys:
        raise AgreementError(f"{name}: no sentence in common")
    g, p = [gold[k] for k in keys], [other[k] for k in keys]
    m = metrics(g, p)
    return {
        "pair": name,
        "n": len(keys),
        "accuracy": m["accuracy"],
        "weighted_f1": m["weighted_f1"],
        "macro_f1": m["macro_f1"],
        "disagree": sum(a != b for a, b in zip(g, p)),
        "ci95": bootstrap_ci(g, p),
    }


def compare(
    refs: dict[Key, str], labellers: dict[str, dict[Key, str]], system: dict[Key, str] | None = None
) -> list[dict]:
    """Every labeller against the references and against every other labeller (the first
    named is gold; each pair on the sentences both labelled), and, given the classifier's
    labels, the classifier against each of them and against the sentences where the
    references and every labeller who labelled them agree."""
    out = [_score(f"{who} vs reference", refs, lab) for who, lab in sorted(labellers.items())]
    out += [_score(f"{b} vs {a}", labellers[a], labellers[b]) for a, b in combinations(sorted(labellers), 2)]
    if system is not None:
        out.append(_score("system vs reference", refs, system))
        out += [_score(f"system vs {who}", lab, system) for who, lab in sorted(labellers.items())]
        # a labeller who only broke ties (labelled where the others split) counts where it labelled
        unanimous = {k: v for k, v in refs.items() if all(lab[k] == v for lab in labellers.values() if k in lab)}
        if unanimous:
            out.append(_score("system vs unanimous", unanimous, system))
    return out
