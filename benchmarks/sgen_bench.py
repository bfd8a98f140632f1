"""sgen benchmark: embedded generator time per sentence, beat alignment against a
random-timing baseline, limit / velocity fractions; retarget time per shared BVH.

    python -m benchmarks.sgen_bench [--out sgen_bench.json] [--repeat 5]

Speech is made here with espeak-ng from the sentences below (written for this
benchmark, not from the shared transcripts), resampled to 16 kHz like ASR's output.
"""

from __future__ import annotations

import argparse
import glob
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import soundfile as sf

from common.joints import VMAX, within_limits
from common.paths import shared_data
from services.sgen.bvh import read_bvh
from services.sgen.embedded import generate
from services.sgen.metrics import report
from services.sgen.prosody import analyse
from services.sgen.retarget import RetargetOptions, retarget_motion

SENTENCES = [
    "The garden behind the old library fills with tulips every spring.",
    "We drove along the coast for hours and stopped only once for coffee.",
    "If the printer jams again, just lift the cover and pull the paper out gently.",
    "My neighbour has three cats, and each of them sleeps on a different windowsill.",
    "Tomorrow the train leaves a little earlier than usual, so set an alarm.",
    "Maybe you could bring the blue folder when you come back this afternoon.",
    "Everything in this box needs to be sorted before the end of the week.",
    "The concert was loud, but the band played all of our favourite songs.",
    "Honestly, I am not sure whether the museum opens on public holidays.",
    "Pour the water slowly, wait a minute, and then stir it all together.",
    "She painted the fence white and the door a bright shade of green.",
    "There is a small bakery on the corner that sells wonderful almond cake.",
]
BVH_DIR = shared_data("bvh")


def speak(text: str, wav: Path, speed: int) -> tuple[np.ndarray, int]:
    subprocess.run(["espeak-ng", "-s", str(speed), "-w", str(wav), text], check=True)
    x, sr = sf.read(str(wav), dtype="int16")
    n = int(round(len(x) * 16000 / sr))
    return np.interp(np.linspace(0, len(x) - 1, n), np.arange(len(x)), x.astype(float)).astype(np.int16), 16000


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="sgen_bench.json")
    ap.add_argument("--repeat", type=int, default=5, help="timed runs per sentence (median kept)")
    args = ap.parse_args()
    if shutil.which("espeak-ng") is None:
        print("espeak-ng is needed", file=sys.stderr)
        return 2
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for i, text in enumerate(SENTENCES):
            x, sr = speak(text, Path(d) / f"{i}.wav", 140 + 15 * (i % 4))
            generate(x, sr, text, seed=i)  # warm-up
            ms = []
            for _ in range(args.repeat):
                t = time.perf_counter()
                g = generate(x, sr, text, seed=i)
                ms.append(1000 * (time.perf_counter() - t))
            rep = report(g.times, g.angles, analyse(x, sr).onsets)
            ba = rep["beat_alignment"]
            rows.append(
                {
                    "sentence": i,
                    "duration_s": round(len(x) / sr, 3),
                    "ms": round(float(np.median(ms)), 2),
                    "strokes": g.info["strokes"],
                    "gestures": g.info["gestures"],
                    "beat_alignment": ba["score"],
                    "random_baseline": ba["random_baseline"],
                    "frac_frames_at_limit": rep["frac_frames_at_limit"],
                    "peak_velocity_ratio": rep["peak_velocity_ratio"],
                    "mean_abs_jerk": rep["mean_abs_jerk"],
                    "within_limits": within_limits(g.angles),
                }
            )
    retarget = []
    for f in sorted(glob.glob(str(BVH_DIR / "*.bvh"))):
        t = time.perf_counter()
        m = read_bvh(f)
        rt = retarget_motion(m, RetargetOptions(rate_hz=25))
        rt_ms = 1000 * (time.perf_counter() - t)
        v = np.abs(np.diff(rt.angles, axis=0)) / np.diff(rt.times)[:, None]
        retarget.append(
            {
                "file": Path(f).name,
                "skeleton": rt.info["skeleton"],
                "frames": m.n_frames,
                "ms": round(rt_ms, 1),
                "ms_per_frame": round(rt_ms / m.n_frames, 3),
                "velocity_limited_frames": rt.info["velocity_limited_frames"],
                "peak_velocity_ratio": round(float((v / VMAX).max()), 3),
                "within_limits": within_limits(rt.angles),
            }
        )
    ba = np.array([r["beat_alignment"] for r in rows], float)
    base = np.array([r["random_baseline"] for r in rows], float)
    summary = {
        "sentences": len(rows),
        "ms_per_sentence_median": round(float(np.median([r["ms"] for r in rows])), 2),
        "ms_per_sentence_max": round(float(np.max([r["ms"] for r in rows])), 2),
        "beat_alignment_mean": round(float(ba.mean()), 4),
        "random_baseline_mean": round(float(base.mean()), 4),
        "sentences_above_baseline": int(np.sum(ba > base)),
        "frac_frames_at_limit_mean": round(float(np.mean([r["frac_frames_at_limit"] for r in rows])), 4),
        "peak_velocity_ratio_max": round(float(np.max([r["peak_velocity_ratio"] for r in rows])), 3),
        "all_within_limits": all(r["within_limits"] for r in rows + retarget),
    }
    out = {"summary": summary, "sentences": rows, "retarget": retarget}
    Path(args.out).write_text(json.dumps(out, indent=1))
    for k, v in summary.items():
        print(f"{k:28s} {v}")
    for r in retarget:
        print(f"retarget {r['file'][:40]:40s} {r['skeleton']:8s} {r['frames']:4d} frames {r['ms']:7.1f} ms")
    print(f"-> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
