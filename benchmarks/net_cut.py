"""A link cut, repeated: how fast the robot reaches its safe pose and comes back.

    sudo .venv/bin/python -m benchmarks.net_cut [--runs 5] [--cut-s 30] [--out FILE.json]
    .venv/bin/python -m benchmarks.net_cut --moves-only      # no root: the move times alone

Network part (root, ``ip netns``): the site router, a robot host running the real
motion arbiter (record backend, the deployed [motion] table) and a GPU PC running the
real gsd and sgen, in network namespaces, TLS and ACL, with the deployed lease and
reconnect period (deploy/hosts/). Each run holds the arm out mid-gesture, cuts the
robot host's link for ``--cut-s`` and restores it (tests/deploy/cutrig.py). Per run,
seconds after the cut: ``detect`` (the arbiter drops the gesture), ``safe_move_start``
(its first command of the safe move), ``safe_reached`` (its MotionState at the safe
pose); seconds after the link's return: ``services_back`` (the robot host sees gsd and
sgen again) and ``resumed`` (a new sentence's gesture starts). Targets: safe pose
within 1 s of the cut, full recovery within 2 s of the return.

Move part (pure, simulated clock): how long the arbiter's move to the safe pose takes
once started, from typical poses: every 0.2 s of the recorded mimic and sgen gestures
of tests/recordings/ and a few fixed poses. This is what is left of the 1 s after the
lease. Prints one JSON object (median / max of each number).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import statistics
import sys
from pathlib import Path

import numpy as np

from benchmarks._report import emit
from common.joints import INDEX, REST_POSE
from common.messages import Trajectory

REPO = Path(__file__).resolve().parent.parent

RECORDING = REPO / "tests" / "recordings" / "labels_trajectories.mcap"


def moves() -> dict:
    from common.codec import decode
    from common.recording import read
    from tests.deploy.cutrig import FORWARD, SAFE, hold_pose, safe_move

    logging.disable(logging.WARNING)
    out: dict = {"gestures": {}, "poses": {}}
    for m in read(RECORDING):
        if "trajectory" not in m.key:
            continue
        tr = decode(m.payload, Trajectory)
        res = [r for r in (safe_move(tr, t) for t in np.arange(0.2, float(tr.times[-1]), 0.2)) if r]
        ts = [r["reached_s"] for r in res]
        out["gestures"][f"{tr.source} {tr.utterance_id}"] = {
            "n": len(ts),
            "median_s": round(statistics.median(ts), 3),
            "max_s": round(max(ts), 3),
            "max_distance_rad": round(max(r["distance_rad"] for r in res), 2),
            "max_overshoot_rad": round(max(r["overshoot_rad"] for r in res), 3),
        }
    raised = SAFE.copy()
    raised[INDEX["RShoulderPitch"]] = -1.5
    top = SAFE.copy()
    top[[INDEX["LShoulderPitch"], INDEX["RShoulderPitch"]]] = -2.0
    for name, pose in (
        ("rest", REST_POSE),
        ("arms held forward (the cut test's)", FORWARD),
        ("right arm raised", raised),
        ("both arms straight up", top),
    ):
        r = safe_move(hold_pose(pose), 3.0)
        out["poses"][name] = {k: round(v, 3) for k, v in r.items()} if r else None
    logging.disable(logging.NOTSET)
    out["gestures_max_s"] = max(g["max_s"] for g in out["gestures"].values())
    return out


def network(runs: int, cut_s: float) -> dict:
    from tests.deploy.cutrig import running_rig

    with running_rig() as rig:
        results = []
        for i in range(runs):
            r = rig.measure(cut_s)
            print(json.dumps({"run": i, **r}), file=sys.stderr, flush=True)
            results.append(r)
    summary = {}
    for k in ("cut_s", "detect_s", "safe_move_start_s", "safe_reached_s", "services_back_s", "resumed_s"):
        v = [r[k] for r in results]
        summary[k] = {"median": round(statistics.median(v), 3), "max": round(max(v), 3)}
    return {
        "runs": results,
        "summary": summary,
        "link": rig.link,
        "met": {
            "safe_pose_within_1s": summary["safe_reached_s"]["max"] <= 1.0,
            "safe_move_started_within_1s": summary["safe_move_start_s"]["max"] <= 1.0,
            "recovered_within_2s": summary["resumed_s"]["max"] <= 2.0,
        },
    }


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=5, help="cuts to measure")
    p.add_argument("--cut-s", type=float, default=30.0, help="how long each cut lasts")
    p.add_argument("--moves-only", action="store_true", help="only the simulated move times (no root needed)")
    p.add_argument("--out", default=None, help="also write the JSON here")
    args = p.parse_args()
    res: dict = {"moves": moves(), "load_avg": [round(x, 2) for x in os.getloadavg()]}
    if not args.moves_only:
        from tests.deploy.netns import unavailable

        why = unavailable()
        if why:
            print(f"net_cut: no network namespaces ({why}); run with --moves-only", file=sys.stderr)
            return 2
        res["network"] = network(args.runs, args.cut_s)
        res["load_avg_after"] = [round(x, 2) for x in os.getloadavg()]
    res["setup"] = {
        "cut_s": args.cut_s,
        "runs": args.runs,
        "motion_backend": "record",
        "state_hz": 50,
        "gsd_backend": os.environ.get("MEDGEST_GSD__BACKEND", "deploy/hosts/gpu.toml's"),
    }
    return emit(res, args.out)


if __name__ == "__main__":
    sys.exit(main())
