"""How fast the arbiter reaches the safe pose when a watched upstream service vanishes.

A real arbiter (record backend) on loopback plays a long gesture; a process announcing
itself as gsd closes mid-gesture (as a crash does: its liveliness token goes). Measured:
loss -> gesture dropped (Outcome), and loss -> safe pose reached (MotionState at 50 Hz).
Across a LAN add the session lease (lease_ms in deploy/hosts, 800 ms) to both.

    python -m benchmarks.motion_upstream [--runs 5] [--out motion_upstream.json]
"""

from __future__ import annotations

import argparse
import json
import socket
import statistics
import threading
import time

import numpy as np

from common import keys
from common.bus import Bus, TransportConfig
from common.joints import SAFE_POSE
from common.messages import Label, MotionState, Outcome, SpeechAct, Trajectory
from services.motion.config import Settings
from services.motion.node import run


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def once(i: int) -> dict:
    ep = f"tcp/127.0.0.1:{_port()}"
    settings = Settings(
        auto_activate=True, state_hz=50, watch_services=["gsd"], backend="record", record_path="/dev/null"
    )
    safe = np.clip(
        SAFE_POSE, settings.engine_config("pepper1").safety.lower, settings.engine_config("pepper1").safety.upper
    )
    stop = threading.Event()
    with (
        Bus(TransportConfig(listen=[ep]), "motion") as a,
        Bus(TransportConfig(connect=[ep]), "bench") as b,
        Bus(TransportConfig(connect=[ep]), "gsd") as gsd,
    ):
        events: dict[str, float] = {}
        executing = threading.Event()

        def on_state(s: MotionState) -> None:
            if s.executing == f"u{i}":
                executing.set()
            if "lost" in events and "safe" not in events and np.allclose(s.pose, safe, atol=1e-2):
                events["safe"] = time.monotonic()

        def on_outcome(o: Outcome) -> None:
            events.setdefault("dropped", time.monotonic())

        b.subscribe(keys.MOTION_STATE, MotionState, on_state)
        b.subscribe(keys.MOTION_OUTCOME, Outcome, on_outcome)
        th = threading.Thread(target=run, args=(settings, a, stop), daemon=True)
        th.start()
        gsd.announce()
        time.sleep(1.0)  # let the arbiter see gsd and subscribe
        t = np.linspace(0, 6, 61)
        angles = np.tile(SAFE_POSE, (61, 1))
        angles[:, 2] = angles[:, 6] = 0.2  # both arms forward: far from the safe pose
        angles = np.clip(
            angles,
            settings.engine_config("pepper1").safety.lower + 0.05,
            settings.engine_config("pepper1").safety.upper - 0.05,
        )
        b.publish(
            keys.SGEN_TRAJECTORY,
            Trajectory(robot="pepper1", utterance_id=f"u{i}", source="sgen", times=t, angles=angles),
        )
        b.publish(
            keys.LABEL,
            Label(
                robot="pepper1",
                utterance_id=f"u{i}",
                label=SpeechAct.NEITHER,
                confidence=1,
                backend="bench",
                latency_ms=0,
                t0=0,
                t1=6,
            ),
        )
        executing.wait(10)
        time.sleep(1.5)  # mid-gesture, arms up front
        events["lost"] = time.monotonic()
        gsd.close()
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and "safe" not in events:
            time.sleep(0.01)
        stop.set()
        th.join(10)
    return {k: round(v - events["lost"], 4) for k, v in events.items() if k != "lost"}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    runs = [once(i) for i in range(args.runs)]
    res = {
        "runs": runs,
        "dropped_s_max": max(r.get("dropped", float("inf")) for r in runs),
        "safe_reached_s_median": statistics.median(r.get("safe", float("inf")) for r in runs),
        "safe_reached_s_max": max(r.get("safe", float("inf")) for r in runs),
    }
    print(json.dumps(res))
    if args.out:
        open(args.out, "w").write(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
