"""Paired check of a rules revision on real clinical sentences it changes.

    python benchmarks/gsd_pairs.py [--pairs services/gsd/data/rules_pairs.tsv] [--out X.json] [-v]

A revision of the rules is tuned on our own written sentences; whether it helps on real
speech is a question for the transcripts. The held-out eval splits are small and
class-enriched, so a revision that changes 0.1 % of real sentences moves them by noise.
This scores a revision where it matters: on the unlabelled transcript sentences (none of
eval_refs.tsv) whose label the revision changed. Those were labelled by hand, blind to
both versions (file, id, label, the ``revision`` that changed them and the ``previous``
version's answer; no text is committed). Per revision it prints how many the previous
version got right and how many the current rules get right.
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from services.gsd import rules  # noqa: E402
from services.gsd.evalset import TRANSCRIPTS  # noqa: E402

PAIRS = ROOT / "services" / "gsd" / "data" / "rules_pairs.tsv"


def load_pairs(path: Path) -> list[dict]:
    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f, delimiter="\t", quoting=csv.QUOTE_NONE))
    texts: dict[tuple[str, str], str] = {}
    for name in sorted({r["file"] for r in rows}):
        for line in (TRANSCRIPTS / name).read_text(encoding="utf-8").splitlines():
            sid, _, text = line.partition("\t")
            texts[(name, sid)] = " ".join(text.split())
    for r in rows:
        r["text"] = texts[(r["file"], r["id"])]
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=Path, default=PAIRS)
    ap.add_argument("--out", type=Path)
    ap.add_argument("-v", action="store_true", help="print the sentences the current rules get wrong")
    args = ap.parse_args()
    try:
        rows = load_pairs(args.pairs)
    except (OSError, KeyError) as exc:
        print(f"gsd_pairs: cannot read {args.pairs} or its transcripts: {exc}", file=sys.stderr)
        return 2
    now = [rules.decide(rules.matches(r["text"]))[0] for r in rows]
    shown = args.pairs.resolve().relative_to(ROOT) if args.pairs.resolve().is_relative_to(ROOT) else args.pairs
    result = {"pairs": str(shown), "rules": rules.MODEL_ID, "revisions": {}}
    for rev in sorted({r["revision"] for r in rows}):
        sel = [(p, r) for p, r in zip(now, rows) if r["revision"] == rev]
        result["revisions"][rev] = {
            "n": len(sel), "previous_right": sum(r["previous"] == r["label"] for _, r in sel),
            "current_right": sum(p == r["label"] for p, r in sel),
            "still_changed": sum(p != r["previous"] for p, r in sel)}
    print(json.dumps(result))
    if args.v:
        for p, r in zip(now, rows):
            if p != r["label"]:
                print(f"  {r['revision']} {r['label']:<11} -> {p:<11} {r['file']} {r['id']}")
    if args.out:
        args.out.write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
