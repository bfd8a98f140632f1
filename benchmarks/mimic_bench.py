"""mimic benchmark: pose + mapping frames/s on one core, fidelity of world-3d vs
reference-2d, and label -> trajectory latency (in the core and over a loopback bus).

    python -m benchmarks.mimic_bench [--out results.json] [--cores 0] [--latency-runs 30]

Targets (issue 5): >= 30 frames/s on one core on raise_arm_thumbs_up.mp4; mean
limb-direction error within 10 deg of the best Pepper can reach and clearly better
than reference-2d; trajectory ready <= 50 ms after the label.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from apps.demo.procs import free_port
from common.paths import shared_data

if TYPE_CHECKING:
    from services.mimic.pipeline import Step

ROOT = Path(__file__).resolve().parents[1]
VIDEO = shared_data("video")


def load_frames(path: Path, width: int | None = None) -> tuple[list[np.ndarray], float]:
    from services.mimic.frames import open_source

    with open_source(str(path)) as src:
        return list(src.frames(width)), src.fps


def throughput(
    frames: list[np.ndarray], fps: float, max_width: int, method: str = "world-3d"
) -> tuple[dict, list[Step]]:
    from services.mimic.config import Settings
    from services.mimic.pipeline import Mimic
    from services.mimic.pose import PoseEstimator

    s = Settings(max_width=max_width)
    m = Mimic(method, s.neutral_pose(), s.map_options(), s.track_options())
    with PoseEstimator(max_width=max_width) as est:
        est.process(frames[0])  # warm-up (graph start)
        pose_s = map_s = 0.0
        steps = []
        for i, rgb in enumerate(frames):
            t0 = time.perf_counter()
            obs = est.process(rgb)
            t1 = time.perf_counter()
            steps.append(m.step(i / fps, obs))
            t2 = time.perf_counter()
            pose_s += t1 - t0
            map_s += t2 - t1
    n = len(frames)
    return {
        "max_width": max_width or frames[0].shape[1],
        "frames": n,
        "frames_with_person": sum(st.person for st in steps),
        "fps": round(n / (pose_s + map_s), 1),
        "pose_ms": round(1000 * pose_s / n, 2),
        "mapping_ms": round(1000 * map_s / n, 3),
    }, steps


def fidelity_cmp(frames: list[np.ndarray], fps: float) -> dict:
    from services.mimic.video import fidelity

    out = {}
    for method in ("world-3d", "reference-2d"):
        _, steps = throughput(frames, fps, 640, method)
        out[method] = fidelity(steps, with_best=True)
    return out


def latency(frames: list[np.ndarray], fps: float, runs: int) -> dict:
    from common import keys
    from common.bus import Bus, TransportConfig, has_subscribers
    from common.messages import CameraFrame, Label, SpeechAct, Trajectory
    from services.mimic.config import Settings
    from services.mimic.core import MimicCore
    from services.mimic.node import serve
    from services.mimic.pose import PoseEstimator

    settings = Settings(wait_for_frames_s=2.0)
    base = time.time()
    with PoseEstimator(max_width=640) as est:
        core = MimicCore(settings, est)
        for i, rgb in enumerate(frames):
            core.process_frame(CameraFrame(robot="pepper1", seq=i, t=base + i / fps, image=rgb))
        dur = (len(frames) - 1) / fps
        rng = np.random.default_rng(0)
        labels = []
        for k in range(runs):
            a = float(rng.uniform(0, dur - 2.0))
            b = float(min(dur, a + rng.uniform(1.0, 4.0)))
            labels.append(
                Label(
                    robot="pepper1",
                    utterance_id=f"u{k}",
                    label=SpeechAct.INSTRUCTION,
                    confidence=1.0,
                    backend="bench",
                    latency_ms=0.0,
                    t0=base + a,
                    t1=base + b,
                )
            )
        core_ms = []
        for lab in labels:
            t0 = time.perf_counter()
            core.trajectory_for(lab)
            core_ms.append(1000 * (time.perf_counter() - t0))
        # over the bus: publish the label, time until the trajectory arrives
        ep = f"tcp/127.0.0.1:{free_port()}"
        got: dict[str, float] = {}
        cv = threading.Condition()

        def on_traj(msg: Trajectory) -> None:
            with cv:
                got[msg.utterance_id] = time.perf_counter()
                cv.notify_all()

        stop = threading.Event()
        with Bus(TransportConfig(listen=[ep]), "mimic") as svc, Bus(TransportConfig(connect=[ep]), "bench") as bus:
            th = threading.Thread(target=serve, args=(settings, svc, stop), kwargs={"core": core}, daemon=True)
            th.start()
            bus.subscribe(keys.MIMIC_TRAJECTORY, Trajectory, on_traj)
            pub = bus.session.declare_publisher(keys.key("pepper1", keys.LABEL))
            while not has_subscribers(pub):
                time.sleep(0.01)
            pub.undeclare()
            time.sleep(0.3)  # let the trajectory subscription reach the service
            bus_ms = []
            for lab in labels:
                sent = time.perf_counter()
                bus.publish(keys.LABEL, lab)

                def arrived(lab: Label = lab) -> bool:
                    return lab.utterance_id in got

                with cv:
                    cv.wait_for(arrived, 5.0)
                if lab.utterance_id in got:
                    bus_ms.append(1000 * (got[lab.utterance_id] - sent))
            stop.set()
            th.join(3)

    def stats(v: list[float]) -> dict:
        return (
            {
                "n": len(v),
                "median_ms": round(statistics.median(v), 2),
                "p90_ms": round(float(np.percentile(v, 90)), 2),
                "max_ms": round(max(v), 2),
            }
            if v
            else {"n": 0}
        )

    return {"core": stats(core_ms), "bus": stats(bus_ms)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None, help="write the results as JSON here")
    ap.add_argument("--cores", default="0", help="CPU cores to pin to, e.g. 0 (one core) or 0,1")
    ap.add_argument("--latency-runs", type=int, default=30)
    args = ap.parse_args()
    cores = {int(c) for c in args.cores.split(",")}
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, cores)
    res: dict = {"cores": sorted(cores), "cpu": os.cpu_count()}
    frames, fps = load_frames(VIDEO / "raise_arm_thumbs_up.mp4")
    res["throughput_raise_arm"] = [throughput(frames, fps, w)[0] for w in (0, 640, 320)]
    for r in res["throughput_raise_arm"]:
        print(
            f"raise-arm, input width {r['max_width']}: {r['fps']} frames/s "
            f"(pose {r['pose_ms']} ms + mapping {r['mapping_ms']} ms per frame)",
            flush=True,
        )
    res["fidelity_raise_arm"] = fidelity_cmp(frames, fps)
    dframes, dfps = load_frames(VIDEO / "dancing_man.mp4")
    res["throughput_dancing_man"] = throughput(dframes, dfps, 640)[0]
    res["fidelity_dancing_man"] = fidelity_cmp(dframes, dfps)
    for clip in ("raise_arm", "dancing_man"):
        f = res[f"fidelity_{clip}"]
        w, r = f["world-3d"], f["reference-2d"]
        print(
            f"{clip}: limb error world-3d mean {w['mean']} p90 {w['p90']} deg | reference-2d mean {r['mean']} "
            f"p90 {r['p90']} deg | best reachable mean {w['best_reachable']['mean']} deg ({w['samples']} limb samples)",
            flush=True,
        )
    res["latency"] = latency(frames, fps, args.latency_runs)
    lat = res["latency"]
    print(
        f"label -> trajectory: core median {lat['core']['median_ms']} ms (max {lat['core']['max_ms']}), "
        f"over the bus median {lat['bus'].get('median_ms')} ms (p90 {lat['bus'].get('p90_ms')}, "
        f"max {lat['bus'].get('max_ms')})",
        flush=True,
    )
    if args.out:
        Path(args.out).write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
