"""Gesture sentence detection benchmark on real clinical sentences.

    python benchmarks/gsd_bench.py [--out gsd_bench.json] [--backends embedded,rules] [--split test]

1. Materialises the hand-labelled evaluation set (services/gsd/data/eval_refs.tsv:
   references into ../shared/data/transcripts, labelled by hand per
   annotation-guidelines.md) into a temporary folder: the ``dev`` half (used for error
   analysis while building the rules and the training phrases), the held-out ``test``
   half (only ever scored) and ``all``. Then the sentences of services/gsd/data/heldout/*.tsv
   (split ``written-heldout``): our own, written blind to the rules by writers whose sentences
   no rules revision was built from, and kept out of training: how the classifier does on
   phrasing that neither the corpora nor our training sets hold.
2. Runs ``medgest gsd eval`` once per backend and split, each in its own process (so
   ``peak_rss_mb`` is that backend's), one sentence at a time as the service does.
3. Prints a table (with a 95 % bootstrap interval of weighted and macro F1 over the split's
   sentences: the splits hold a few hundred, so a sentence or two moves them) and writes every
   result to --out.
Targets (issue 4, this machine): embedded weighted F1 >= 0.95, macro F1 >= 0.90, zero
UNKNOWN, p50 <= 10 ms per sentence, <= 400 MB peak RSS. The paper's best (qwen3:8b on an
RTX 4090): accuracy 0.90, weighted precision 0.93, weighted F1 0.91 at 7.2 GB GPU memory.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

from common.paths import shared_data
from services.gsd.evalset import PARTS
from services.gsd.tsv import read_labelled, write_labelled

HELDOUT = Path(__file__).parents[1] / "services" / "gsd" / "data" / "heldout"
KEYS = ("n", "accuracy", "weighted_precision", "weighted_f1", "macro_f1", "unknown", "latency_ms_p50",
        "latency_ms_p95", "peak_rss_mb")


def gsd(*args: str) -> None:
    subprocess.run([sys.executable, "-m", "common.cli", "gsd", *args], check=True, stdout=subprocess.DEVNULL)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="gsd_bench.json")
    ap.add_argument("--backends", default="embedded,rules", help="comma-separated (embedded, rules, ollama, cascade)")
    held = [p for p in PARTS if p.startswith("test")]
    default_splits = ",".join(held + [p for p in PARTS if p not in held] + ["all"])  # held-out first, then every other part
    ap.add_argument("--splits", default=default_splits,
                    help="comma-separated: any of services.gsd.evalset.SPLITS (default: all of them, held-out first)")
    ap.add_argument("--transcripts", default=str(shared_data("transcripts")))
    ap.add_argument("--plots", default=None, help="folder for confusion-matrix PNGs")
    ap.add_argument("--heldout", default=str(HELDOUT), help="folder of held-out written TSVs ('' to skip)")
    args = ap.parse_args()
    results: dict = {"machine": {"python": platform.python_version(), "cpu": platform.processor() or platform.machine(),
                                 "cores": os.cpu_count(), "loadavg_before": os.getloadavg()},
                     "runs": []}
    with tempfile.TemporaryDirectory() as tmp:
        inputs = []
        for split in args.splits.split(","):
            tsv = Path(tmp) / f"eval_{split}.tsv"
            gsd("eval-set", "--split", split, "--out", str(tsv), "--transcripts", args.transcripts)
            inputs.append((split, tsv, f"eval_refs.tsv[{split}]"))
        held = sorted(Path(args.heldout).glob("*.tsv")) if args.heldout else []
        if held:
            tsv = Path(tmp) / "eval_written-heldout.tsv"
            write_labelled(tsv, [row for f in held for row in read_labelled(f)])
            inputs.append(("written-heldout", tsv, "+".join(f.name for f in held)))
        for split, tsv, source in inputs:
            for backend in args.backends.split(","):
                out = Path(tmp) / f"{backend}_{split}.json"
                extra = ["--plot", str(Path(args.plots) / f"gsd_{backend}_{split}.png")] if args.plots else []
                gsd("eval", "--input", str(tsv), "--backend", backend, "--json", str(out), "--no-progress", *extra)
                r = json.loads(out.read_text())
                r.update(split=split, input=source)
                results["runs"].append(r)
    results["machine"]["loadavg_after"] = os.getloadavg()
    print(f"load average before/after: {results['machine']['loadavg_before'][0]:.2f} / "
          f"{results['machine']['loadavg_after'][0]:.2f} on {os.cpu_count()} cores (latency rises with other load)")
    print(f"{'backend':10s} {'split':5s} " + " ".join(f"{k:>18s}" for k in KEYS)
          + f" {'weighted_f1 95% CI':>18s} {'macro_f1 95% CI':>18s}")
    for r in results["runs"]:
        cells = [f"{r[k]:18.3f}" if isinstance(r[k], float) else f"{r[k]:18d}" for k in KEYS]
        cells += [f"{'%.3f-%.3f' % tuple(r['ci95'][k]):>18s}" for k in ("weighted_f1", "macro_f1")]
        print(f"{r['backend']:10s} {r['split']:5s} " + " ".join(cells))
    Path(args.out).write_text(json.dumps(results, indent=2))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
