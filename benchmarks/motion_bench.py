"""Motion benchmark: control-loop timing, watchdog / estop latency, safety-stage cost.

    python -m benchmarks.motion_bench [--seconds 20] [--out motion_bench.json]

1. Control loop: the arbiter's Controller driving the PyBullet Pepper at 50 Hz while
   gestures play back to back for ``--seconds``; tick period jitter = |period - 20 ms|
   (p50 / p99 / max), and the work per tick (engine tick + backend send); once at normal
   priority and once with the control thread at SCHED_FIFO 10 (``rt_priority``),
   which a shared, loaded machine needs to hold the target.
2. Watchdogs, each repeated 5 times on the same loop:
   - deadman (heartbeat_timeout_s=0.3): upstream silent during a gesture -> the
     gesture is dropped and the move to the safe pose starts (time from the last
     upstream message); and the time until the safe pose is reached;
   - backend stops answering (NAOqi backend, ALMotion fake whose calls hang, 0.2 s call
     deadline): time from the hang to the fault (gesture dropped, loop still ticking);
   - estop: time from the command to the last command sent.
3. Safety stage: make_safe on 100k noisy frames.
Targets (issue 7): p99 jitter <= 5 ms; watchdog to safe pose <= 0.5 s after inputs stop
(``--heartbeat`` sets the deadman timeout measured; the move itself is velocity- and
acceleration-limited, so reaching the pose takes that timeout plus ~0.3 s).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import platform
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from common.joints import REST_POSE, SAFE_POSE
from common.messages import Label, MotionCommand, SpeechAct, Trajectory
from services.motion import backends
from services.motion.backends.naoqi import NaoqiBackend
from services.motion.config import Settings
from services.motion.controller import Controller
from services.motion.engine import Engine, TickOut
from services.motion.planner import Planner
from services.motion.safety import make_safe

ROOT = Path(__file__).resolve().parents[1]


def gesture(uid: str, duration: float, amp: float = 0.6) -> tuple[Label, Trajectory]:
    t = np.linspace(0, duration, int(duration * 25) + 1)
    s = (1 - np.cos(2 * np.pi * t / duration)) / 2
    d = np.array([0.3, 0.1, -amp, amp / 2, 0.4, -amp / 2, -amp, -amp / 2, -0.4, amp / 2, 0.1, 0.1])
    lab = Label(
        robot="pepper1",
        utterance_id=uid,
        label=SpeechAct.CONSENT,
        confidence=1,
        backend="bench",
        latency_ms=0,
        t0=0,
        t1=1,
        utterance_stamp=time.time(),
    )
    return lab, Trajectory(
        robot="pepper1", utterance_id=uid, source="mimic", times=t, angles=REST_POSE + np.outer(s, d)
    )


class Rig:
    def __init__(self, backend, rt_priority: int = 0, **settings):
        self.settings = Settings(auto_activate=True, **settings)
        self.engine = Engine(self.settings.engine_config("pepper1"), active=True, planner=Planner(threaded=True))
        self.outs: list[tuple[float, TickOut]] = []
        self.cv = threading.Condition()
        self.sent_at: list[tuple[float, np.ndarray]] = []
        self.backend = backend
        orig = backend.send

        def send(q):
            r = orig(q)
            self.sent_at.append((time.monotonic(), np.array(q)))
            return r

        backend.send = send
        self.ctl = Controller(self.engine, backend, self.sink, reconnect_s=0.2, rt_priority=rt_priority)
        self.stop = threading.Event()
        self.threads = self.ctl.start(self.stop)

    def sink(self, out):
        with self.cv:
            self.outs.append((time.monotonic(), out))
            self.cv.notify_all()

    def outcomes(self):
        return [(t, o) for t, out in self.outs for o in out.outcomes]

    def wait_outcomes(self, n, timeout=60):
        with self.cv:
            self.cv.wait_for(lambda: len(self.outcomes()) >= n, timeout)
        return self.outcomes()

    def play(self, uid, duration):
        lab, tr = gesture(uid, duration)
        self.ctl.on_trajectory(tr)
        self.ctl.on_label(lab)

    def close(self):
        self.stop.set()
        for t in self.threads:
            t.join(5)


def control_loop(seconds: float, rt_priority: int = 0) -> dict:
    rig = Rig(backends.create("pybullet", Settings()), rt_priority=rt_priority)
    try:
        n = 0
        t_end = time.monotonic() + seconds
        while time.monotonic() < t_end:
            rig.play(f"g{n}", 2.0)
            n += 1
            rig.wait_outcomes(n)
        # work per tick: time the same calls outside the loop
        j = rig.ctl.jitter_ms()
    finally:
        rig.close()
    be = backends.create("pybullet", Settings())
    eng = Engine(Settings().engine_config("pepper1"), active=True)
    lab, tr = gesture("w", 30.0)
    eng.on_trajectory(tr, 0.0)
    eng.on_label(lab, 0.0)
    work = []
    with be:
        for k in range(500):
            t0 = time.perf_counter()
            out = eng.tick(0.02 * (k + 1))
            if out.command is not None:
                be.send(out.command)
            work.append((time.perf_counter() - t0) * 1000)
    return {
        "rt_priority": rt_priority,
        "load_avg_after": os.getloadavg(),
        "ticks": int(len(j) + 1),
        "gestures": n,
        "jitter_ms_p50": float(np.percentile(j, 50)),
        "jitter_ms_p99": float(np.percentile(j, 99)),
        "jitter_ms_max": float(np.max(j)),
        "tick_work_ms_p50": float(np.percentile(work, 50)),
        "tick_work_ms_p99": float(np.percentile(work, 99)),
    }


def deadman(heartbeat: float, repeats: int = 5) -> dict:
    rig = Rig(backends.create("pybullet", Settings()), heartbeat_timeout_s=heartbeat)
    safe = np.clip(SAFE_POSE, rig.engine.cfg.safety.lower, rig.engine.cfg.safety.upper)
    detect, reach = [], []
    try:
        for k in range(repeats):
            n = len(rig.outcomes())
            rig.play(f"d{k}", 6.0)
            t_silent = time.monotonic()  # nothing more is sent from here on
            ((t_out, o),) = rig.wait_outcomes(n + 1)[n:]
            assert o.reason == "upstream silent", o.reason
            detect.append(t_out - t_silent)
            end = time.monotonic() + 10
            while time.monotonic() < end:
                hits = [t for t, q in rig.sent_at if t > t_out and np.allclose(q, safe, atol=1e-3)]
                if hits:
                    reach.append(hits[0] - t_silent)
                    break
                rig.stop.wait(0.01)
            rig.ctl.on_command(MotionCommand(robot="pepper1", command="activate"))  # upstream speaks again
            rig.stop.wait(0.5)
    finally:
        rig.close()
    return {
        "heartbeat_timeout_s": heartbeat,
        "detect_and_start_safe_s_max": max(detect),
        "safe_pose_reached_s_max": max(reach),
        "detect_and_start_safe_s": [round(x, 4) for x in detect],
        "safe_pose_reached_s": [round(x, 4) for x in reach],
    }


class HangingMotion:
    def __init__(self):
        self.hang = threading.Event()
        self.free = threading.Event()
        self.angles = list(REST_POSE)

    def _h(self):
        if self.hang.is_set():
            self.free.wait(30)

    def angleInterpolation(self, names, angles, times, absolute):
        self._h()

    def setAngles(self, names, angles, speed):
        self._h()
        self.angles = list(angles)

    def setStiffnesses(self, names, values):
        self._h()

    def getAngles(self, names, sensors):
        self._h()
        return self.angles


def backend_silent(repeats: int = 5) -> dict:
    lat = []
    for k in range(repeats):
        fake = HangingMotion()

        def factory(url: str, fake: HangingMotion = fake) -> tuple[HangingMotion, None]:
            return fake, None

        rig = Rig(NaoqiBackend("tcp://fake:9559", call_timeout_s=0.2, factory=factory))
        try:
            rig.play(f"b{k}", 4.0)
            end = time.monotonic() + 5
            while time.monotonic() < end and len(rig.sent_at) < 25:
                rig.stop.wait(0.01)
            fake.hang.set()
            t_hang = time.monotonic()
            ((t_out, o),) = rig.wait_outcomes(1)
            assert "backend fault" in o.reason
            lat.append(t_out - t_hang)
        finally:
            fake.free.set()
            rig.close()
    return {"call_timeout_s": 0.2, "fault_after_hang_s": [round(x, 4) for x in lat], "max_s": max(lat)}


def estop(repeats: int = 5) -> dict:
    rig = Rig(backends.create("pybullet", Settings()))
    lat = []
    try:
        for k in range(repeats):
            rig.play(f"e{k}", 4.0)
            rig.stop.wait(1.0)
            t_cmd = time.monotonic()
            rig.ctl.on_command(MotionCommand(robot="pepper1", command="estop"))
            rig.stop.wait(0.5)
            after = [t for t, _ in rig.sent_at if t > t_cmd]
            lat.append((max(after) - t_cmd) if after else 0.0)
            rig.ctl.on_command(MotionCommand(robot="pepper1", command="release"))
            rig.ctl.on_command(MotionCommand(robot="pepper1", command="activate"))
    finally:
        rig.close()
    return {"last_send_after_estop_s": [round(x, 4) for x in lat], "max_s": max(lat)}


def safety_cost() -> dict:
    rng = np.random.default_rng(0)
    n = 100_000
    t, a = np.cumsum(rng.uniform(0, 0.01, n)), rng.normal(0, 2, (n, 12))
    t0 = time.perf_counter()
    out = make_safe(t, a, start_pose=REST_POSE, end_pose=REST_POSE)
    return {"frames": n, "seconds": round(time.perf_counter() - t0, 4), "output_frames": len(out.times)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--out", default="motion_bench.json")
    ap.add_argument("--heartbeat", type=float, default=0.3, help="deadman timeout to measure (s)")
    args = ap.parse_args()
    logging.basicConfig(level=logging.CRITICAL)  # the faults below are provoked on purpose
    res: dict[str, Any] = {
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count(), "load_avg": os.getloadavg()}
    }
    res["control_loop"] = control_loop(args.seconds)
    print("control loop:", json.dumps(res["control_loop"]))
    res["control_loop_rt"] = control_loop(args.seconds, rt_priority=10)
    print("control loop SCHED_FIFO 10:", json.dumps(res["control_loop_rt"]))
    res["deadman"] = deadman(args.heartbeat)
    print("deadman:", json.dumps(res["deadman"]))
    res["backend_silent"] = backend_silent()
    print("backend silent:", json.dumps(res["backend_silent"]))
    res["estop"] = estop()
    print("estop:", json.dumps(res["estop"]))
    res["safety_100k"] = safety_cost()
    print("safety 100k:", json.dumps(res["safety_100k"]))
    res["targets"] = {
        "jitter_p99_le_5ms": res["control_loop"]["jitter_ms_p99"] <= 5.0,
        "jitter_p99_le_5ms_rt": res["control_loop_rt"]["jitter_ms_p99"] <= 5.0,
        "deadman_starts_safe_le_0_5s": res["deadman"]["detect_and_start_safe_s_max"] <= 0.5,
        "deadman_reaches_safe_le_0_5s": res["deadman"]["safe_pose_reached_s_max"] <= 0.5,
    }
    Path(args.out).write_text(json.dumps(res, indent=2))
    print("targets:", res["targets"], "->", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
