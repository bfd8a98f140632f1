"""Sentences said during a link cut: after the return, are their gestures dropped as
stale or played late?

    sudo .venv/bin/python -m benchmarks.motion_stale [--cut-s 30] [--every 4] [--max-lateness S] [--out FILE.json]

The rig of tests/deploy/cutrig.py (root, ``ip netns``): the site router with TLS and
ACL, a robot host running the real motion arbiter (record backend, the deployed
[motion] table, watching gsd and sgen) and a GPU PC running the real gsd and sgen,
with the deployed lease. The robot host's link goes down for ``--cut-s``; meanwhile
its asr (the rig's agent) says one of our own sentences every ``--every`` s, each with
a mimic trajectory; gsd labels them only after the return. Per sentence: how it ended
(executed, or dropped and why) and, if it played, how late its gesture started after
the sentence was said. ``--max-lateness`` sets the arbiter's max_lateness_s
(MEDGEST_MOTION__MAX_LATENESS_S; 0 = off, the old behaviour: every one plays, late);
default: the deployed setting. Prints one JSON object.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from benchmarks._report import emit

REPO = Path(__file__).resolve().parent.parent

#: our own sentences (not from the shared transcripts)
SENTENCES = (
    "Please lift your left hand up to your shoulder.",
    "The swelling should go down in a few days.",
    "Could you tell me when the pain started?",
    "Now slowly bend your knee towards your chest.",
    "We will call you when the scan is ready.",
    "Try to relax your shoulders for me.",
    "Your blood pressure looks fine today.",
    "Keep your arm still while I check it.",
)


def measure(cut_s: float, every: float) -> dict:
    from common import keys
    from services.motion.config import Settings
    from tests.deploy.cutrig import running_rig

    with running_rig() as rig:
        lan = rig.lan
        w = rig.watch["pepper1"]
        rig.wait_idle()
        t_cut = time.time()
        lan.cut("robot")
        said: list[str] = []
        while time.time() - t_cut + every <= cut_s:
            said.append(rig.say(SENTENCES[len(said) % len(SENTENCES)], 2.0))
            time.sleep(max(0.0, t_cut + len(said) * every - time.time()))
        time.sleep(max(0.0, cut_s - (time.time() - t_cut)))
        lan.restore("robot")
        t_back = time.time()
        ended = w.wait(lambda evs: set(said) <= set(rig.outcomes()), 120)
        outs = rig.outcomes()
        said_t = {e["id"]: e["t"] for e in w.events if e["ev"] == "said"}
        starts: dict[str, float] = {}
        for s in rig.states(since=t_back - 1.0):
            if s["executing"] in said and s["executing"] not in starts:
                starts[s["executing"]] = s["stamp"]
        labels = {e["id"]: e["label"] for e in w.events if e["ev"] == "recv" and e["stream"] == keys.LABEL}
    rows = []
    for uid in said:
        o = outs.get(uid, {})
        rows.append(
            {
                "id": uid,
                "said_s_before_return": round(t_back - said_t[uid], 2),
                "label": labels.get(uid),
                "status": o.get("status", "no outcome"),
                "reason": o.get("reason", ""),
                "source": o.get("source"),
                "started_s_after_said": round(starts[uid] - said_t[uid], 2) if uid in starts else None,
            }
        )
    played = [r["started_s_after_said"] for r in rows if r["status"] == "executed" and r["started_s_after_said"]]
    return {
        "max_lateness_s": Settings().max_lateness_s
        if "MEDGEST_MOTION__MAX_LATENESS_S" not in os.environ
        else float(os.environ["MEDGEST_MOTION__MAX_LATENESS_S"]),
        "cut_s": round(t_back - t_cut, 2),
        "said": len(said),
        "every_utterance_ended": bool(ended),
        "executed": sum(r["status"] == "executed" for r in rows),
        "dropped_stale": sum(r["reason"].startswith("stale") for r in rows),
        "dropped_other": sum(r["status"] == "dropped" and not r["reason"].startswith("stale") for r in rows),
        "played_lateness_s_max": max(played) if played else None,
        "sentences": rows,
    }


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cut-s", type=float, default=30.0, help="how long the cut lasts")
    p.add_argument("--every", type=float, default=4.0, help="a sentence every this many seconds during the cut")
    p.add_argument("--max-lateness", type=float, default=None, help="the arbiter's max_lateness_s (0: off)")
    p.add_argument("--out", default=None, help="also write the JSON here")
    args = p.parse_args()
    from tests.deploy.netns import unavailable

    why = unavailable()
    if why:
        print(f"motion_stale: no network namespaces ({why})", file=sys.stderr)
        return 2
    if args.max_lateness is not None:
        os.environ["MEDGEST_MOTION__MAX_LATENESS_S"] = f"{args.max_lateness:g}"  # the rig's services inherit it
    res = {
        "load_avg": [round(x, 2) for x in os.getloadavg()],
        **measure(args.cut_s, args.every),
        "load_avg_after": [round(x, 2) for x in os.getloadavg()],
    }
    return emit(res, args.out)


if __name__ == "__main__":
    sys.exit(main())
