"""How reliable the gsd references are, and how far the classifier is from a second labeller.

    python -m benchmarks.gsd_agreement [--backend embedded] [--out gsd_agreement.json]

Some eval sets were labelled again, blind, by independent labellers
(services/gsd/data/agreement_refs.tsv). For each such set this prints each labeller against
the references, the labellers against each other, and the classifier against each of them,
with a 95 % bootstrap interval: if two labellers agreed less with each other than the
classifier does with the references, the targets would be above what the labels can tell.
The classifier is scored only on sentences of the frozen test conversations (it trained
on the rest).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from services.gsd.agreement import AgreementError, compare, read_agreement
from services.gsd.corpus import TRANSCRIPTS, CorpusError, conversation, is_frozen, read_refs


def texts_of(keys: set[tuple[str, str]]) -> dict[tuple[str, str], str]:
    out = {}
    for name in sorted({f for f, _ in keys}):
        for line in (TRANSCRIPTS / name).read_text(encoding="utf-8").splitlines():
            sid, _, text = line.partition("\t")
            if (name, sid) in keys:
                out[(name, sid)] = text
    missing = keys - out.keys()
    if missing:
        raise CorpusError(f"{len(missing)} agreement references do not resolve, e.g. {min(missing)}")
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backend", default="embedded", help="classifier to score (embedded, ollama; none: labels only)")
    ap.add_argument("--sets", default="", help="comma-separated relabelled sets to report (default: all)")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    try:
        sets = read_agreement()
        if args.sets:
            unknown = set(args.sets.split(",")) - sets.keys()
            if unknown:
                raise AgreementError(f"no relabelled set {min(unknown)!r}; known: {', '.join(sorted(sets))}")
            sets = {k: v for k, v in sets.items() if k in args.sets.split(",")}
        refs = {(f, i): label for f, i, label in read_refs()}
        keys = {k for labellers in sets.values() for lab in labellers.values() for k in lab}
        texts = texts_of(keys)
        if keys - refs.keys():
            raise AgreementError(f"{len(keys - refs.keys())} agreement references are not in eval_refs.tsv")
    except (AgreementError, CorpusError, OSError) as exc:
        print(f"gsd_agreement: {exc}", file=sys.stderr)
        return 2
    system = None
    if args.backend != "none":
        from services.gsd.config import Settings
        from services.gsd.factory import make_backend

        backend = make_backend(args.backend, Settings(backend=args.backend))
        system = {k: backend.classify(t).label for k, t in texts.items() if is_frozen(conversation(k[1]))}
    result = {"backend": args.backend, "sets": {}}
    for name, labellers in sorted(sets.items()):
        own = set().union(*labellers.values())
        rows = compare({k: refs[k] for k in own}, labellers, system if system and own & system.keys() else None)
        result["sets"][name] = rows
        print(f"\n{name} ({len(own)} sentences)")
        print(f"  {'pair':<24} {'n':>4} {'acc':>6} {'wF1':>6} {'macroF1':>8}  disagree  95% interval (wF1 / macro F1)")
        for r in rows:
            w, m = r["ci95"]["weighted_f1"], r["ci95"]["macro_f1"]
            print(
                f"  {r['pair']:<24} {r['n']:>4} {r['accuracy']:>6.3f} {r['weighted_f1']:>6.3f} {r['macro_f1']:>8.3f}"
                f"  {r['disagree']:>8}  {w[0]:.3f}-{w[1]:.3f} / {m[0]:.3f}-{m[1]:.3f}"
            )
    if args.out:
        args.out.write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
