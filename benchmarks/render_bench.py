"""Film benchmark: the demo's film (1280x720, 25 fps, captions, clinician camera, sound)
rendered from a demo recording, against the recording's own length.

    python -m benchmarks.render_bench [--recording demo-out/recording.mcap] [--workers 2] [--runs 2]

The recording is what ``deploy/demo.sh`` leaves in demo-out/ (nine sentences). Reports per
run the wall time, the film's length, the real-time factor (film s / wall s; target
>= 2), the CPU seconds spent by this process and its children (render workers, ffmpeg),
and the load average, since the machine is often shared.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

from benchmarks._report import emit


def _cpu() -> float:
    me, ch = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + ch.ru_utime + ch.ru_stime


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--recording", default="demo-out/recording.mcap")
    ap.add_argument("--video", default=None, help="clinician's camera clip (default: the shared raise_arm clip)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--runs", type=int, default=2)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    from apps.demo.film import film, read_script
    from common.paths import shared_data

    rec = Path(args.recording)
    if not rec.is_file():
        print(f"render_bench: {rec} does not exist: run deploy/demo.sh first", file=sys.stderr)
        return 2
    video = Path(args.video) if args.video else shared_data("video", "raise_arm_thumbs_up.mp4")
    script = read_script(rec)
    runs = []
    with tempfile.TemporaryDirectory() as d:
        for i in range(args.runs):
            load0 = os.getloadavg()[0]
            c0, t0 = _cpu(), time.perf_counter()
            info = film(script, Path(d) / f"film{i}.mp4", camera=video, workers=args.workers)
            wall, cpu = time.perf_counter() - t0, _cpu() - c0
            runs.append(
                {
                    "wall_s": round(wall, 2),
                    "film_s": round(info["duration_s"], 2),
                    "frames": info["frames"],
                    "realtime_factor": round(info["duration_s"] / wall, 2),
                    "cpu_s": round(cpu, 1),
                    "load_before": round(load0, 2),
                    "load_after": round(os.getloadavg()[0], 2),
                }
            )
    results = {
        "recording": str(rec),
        "sentences": len(script.said),
        "workers": args.workers,
        "cpus": os.cpu_count(),
        "runs": runs,
        "best_realtime_factor": max(r["realtime_factor"] for r in runs),
        "target": ">= 2x real time on 2 cores",
    }
    return emit(results, args.out)


if __name__ == "__main__":
    sys.exit(main())
