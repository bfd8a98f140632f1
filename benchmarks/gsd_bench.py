"""Gesture sentence detection on sentences the committed model never trained on.

    python -m benchmarks.gsd_bench [--backends embedded] [--out gsd_bench.json] [--plots DIR]

1. Writes the frozen test conversations' labelled sentences (``medgest gsd eval-set
   --part frozen``; whole conversations no model trains on or is tuned on), as a whole
   and per corpus, and our held-out written sets (data/heldout, never trained on) to a
   temporary folder.
2. Runs ``medgest gsd eval`` once per backend and set, each in its own process (so
   ``peak_rss_mb`` is that backend's), one sentence at a time as the service does.
3. Prints the gesture-decision F1 (CONSENT or INSTRUCTION vs NEITHER), macro and weighted
   F1 with 95 % bootstrap intervals, UNKNOWN count, p50 / p95 latency and peak RSS.

Targets on 2 cores: gesture F1 >= 0.90, macro F1 >= 0.85, p50 <= 10 ms, RSS <= 400 MB.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from common.paths import shared_data
from services.gsd.corpus import WRITTEN_HELDOUT
from services.gsd.evaluate import SCORE_HEADER, score_cells
from services.gsd.tsv import read_labelled, write_labelled

CORPORA = ("aci_bench", "fareez_osce", "primock57")


def gsd(*args: str) -> None:
    subprocess.run([sys.executable, "-m", "apps.cli", "gsd", *args], check=True, stdout=subprocess.DEVNULL)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="gsd_bench.json")
    ap.add_argument("--backends", default="embedded", help="comma-separated (embedded, ollama, cascade)")
    ap.add_argument("--transcripts", default=str(shared_data("transcripts")))
    ap.add_argument("--plots", default=None, help="folder for confusion-matrix PNGs")
    args = ap.parse_args()
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        inputs = []
        for corpus in (None, *CORPORA):
            name = f"frozen-{corpus}" if corpus else "frozen"
            tsv = Path(tmp) / f"{name}.tsv"
            extra = ["--corpus", corpus] if corpus else []
            gsd("eval-set", "--part", "frozen", "--out", str(tsv), "--transcripts", args.transcripts, *extra)
            inputs.append((name, tsv))
        tsv = Path(tmp) / "written-heldout.tsv"
        write_labelled(tsv, [row for f in sorted(WRITTEN_HELDOUT.glob("*.tsv")) for row in read_labelled(f)])
        inputs.append(("written-heldout", tsv))
        for name, tsv in inputs:
            for backend in args.backends.split(","):
                out = Path(tmp) / f"{backend}_{name}.json"
                plot = ["--plot", str(Path(args.plots) / f"gsd_{backend}_{name}.png")] if args.plots else []
                gsd("eval", "--input", str(tsv), "--backend", backend, "--json", str(out), "--no-progress", *plot)
                r = json.loads(out.read_text())
                r["set"] = name
                runs.append(r)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores (latency rises with other load)")
    print("| backend | set " + SCORE_HEADER + " UNKNOWN | p50 ms | RSS MB |")
    print("|---" * 10 + "|")
    for r in runs:
        print(
            f"| {r['backend']} | {r['set']} {score_cells(r)} {r['unknown']} | {r['latency_ms_p50']:.1f} "
            f"| {r['peak_rss_mb']:.0f} |"
        )
    Path(args.out).write_text(json.dumps({"loadavg": os.getloadavg(), "runs": runs}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
