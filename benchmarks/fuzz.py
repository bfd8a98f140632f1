"""Malformed and hostile inputs against the running chain (issue 20).

A router and the five services run as their own processes on loopback (the arbiter
with the record backend, active). First a calm phase of valid gestures (the baseline
of the control loop on this machine), then every case of benchmarks/fuzz_cases.py on
its stream (bad bytes, wrong or missing fields, NaN/inf, huge arrays, far-future and
past stamps, absurd but valid messages, operator commands out of order), with a valid
gesture every 25 cases so the arbiter moves throughout, then probes that each service
still answers. Reported:

- tried, and rejected: what the services' decoders and cores refused (their
  ServiceState ``rejected`` counters, from before to after the fuzz);
- crashed: services that died, plus handler / worker exceptions they counted;
- limit violations: commands sent outside the joint limits, or further than the
  velocity limit allows in one 50 Hz period (the record backend's file);
- control-loop stall p100: the longest time between two ticks beyond the period
  (the arbiter's ``tick_gap_max_ms``), calm and under fuzz, and between two commands
  while moving (the file);
- worker busy max: the longest one message kept a worker (motion's planner, asr,
  mimic, sgen from their counters; gsd from its labels' latency_ms);
- outcomes: every label the arbiter got has exactly one outcome; the probes' answers.

    python -m benchmarks.fuzz [--rate 40] [--seed 1] [--rt-priority 10] [--out fuzz.json] [--keep DIR]

Exits 1 when a target of issue 20 is missed (``targets`` in the results).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import tempfile
import threading
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from apps.demo.procs import SERVICES, Procs, accepts, free_port, wait_for
from benchmarks._report import emit
from benchmarks.fuzz_cases import ROBOT, T_NOW, all_cases, gesture, label, samples
from common import keys
from common.bus import Bus, TransportConfig
from common.codec import DecodeError, decode
from common.joints import LOWER, UPPER, VMAX
from common.messages import (
    Label,
    MotionCommand,
    Outcome,
    ServiceState,
    SpeechAct,
    Trajectory,
    Utterance,
)
from common.presence import alive_services

DT = 0.02
ERROR_COUNTERS = ("handler_errors", "pose_errors", "trajectory_errors", "generate_failed")


class Watch:
    """What the chain says on the bus: service states, outcomes, gsd's labels."""

    def __init__(self, bus: Bus):
        self.lock = threading.Lock()
        self.states: dict[str, ServiceState] = {}
        self.state_at: dict[str, float] = {}
        self.outcomes: dict[str, list[Outcome]] = defaultdict(list)
        self.gsd_labels: dict[str, Label] = {}
        self.sgen: set[str] = set()
        self.mimic: set[str] = set()
        bus.subscribe_raw(keys.state_key(ROBOT, "*"), self._state)
        bus.subscribe(keys.MOTION_OUTCOME, Outcome, self._outcome)
        bus.subscribe(keys.LABEL, Label, self._label)
        bus.subscribe(keys.SGEN_TRAJECTORY, Trajectory, lambda t: self._traj(self.sgen, t))
        bus.subscribe(keys.MIMIC_TRAJECTORY, Trajectory, lambda t: self._traj(self.mimic, t))

    def _state(self, sample: Any) -> None:
        try:
            s = decode(sample.payload.to_bytes(), ServiceState)
        except DecodeError:
            return
        with self.lock:
            self.states[s.service], self.state_at[s.service] = s, time.monotonic()

    def _outcome(self, o: Outcome) -> None:
        with self.lock:
            self.outcomes[o.utterance_id].append(o)

    def _label(self, m: Label) -> None:
        if m.backend != "fuzz":
            with self.lock:
                self.gsd_labels[m.utterance_id] = m

    def _traj(self, into: set[str], t: Trajectory) -> None:
        with self.lock:
            into.add(t.utterance_id)

    def fresh(self, after: float, timeout: float = 15.0) -> dict[str, ServiceState]:
        """Each service's first state published after ``after`` (monotonic)."""
        wait_for(lambda: all(self.state_at.get(s, 0) > after for s in SERVICES), timeout, 0.1)
        with self.lock:
            return dict(self.states)


def counter(states: dict[str, ServiceState], svc: str, name: str) -> int:
    """A count from a service's state: its bus counters, else its info (the arbiter's own)."""
    s = states.get(svc)
    if s is None:
        return 0
    v = s.counters.get(name, s.info.get(name, 0))
    return int(v) if isinstance(v, (int, float)) else 0


def carrier(bus: Bus, uid: str, seconds: float = 2.0) -> None:
    t, a = gesture(n=int(seconds / 0.04) + 1)
    bus.publish(keys.SGEN_TRAJECTORY, Trajectory(robot=ROBOT, utterance_id=uid, source="sgen", times=t, angles=a))
    bus.publish(keys.LABEL, label(uid, SpeechAct.NEITHER))


def motion_stats(record: Path, t_from: float, t_to: float) -> dict[str, Any]:
    """Limit violations and gaps between commands while moving, in [t_from, t_to] (unix)."""
    lines = [json.loads(x) for x in record.read_text().splitlines() if '"angles"' in x]
    t = np.array([x["t"] for x in lines])
    q = np.array([x["angles"] for x in lines]).reshape(-1, 12)
    sel = (t >= t_from) & (t <= t_to)
    t, q = t[sel], q[sel]
    out: dict[str, Any] = {"commands": int(len(t))}
    out["position_violations"] = int(np.count_nonzero((q < LOWER - 1e-9) | (q > UPPER + 1e-9)))
    step = np.abs(np.diff(q, axis=0))
    out["velocity_violations"] = int(np.count_nonzero(step > VMAX * DT * (1 + 1e-6)))
    out["max_step_of_bound"] = round(float(np.max(step / (VMAX * DT))) if len(step) else 0.0, 3)
    gaps = np.diff(t)
    moving = gaps[gaps < 0.5]  # mostly within one motion (a gesture's end and the next's start also count)
    out["command_gap_p99_ms"] = round(float(np.percentile(moving, 99)) * 1000, 1) if len(moving) else None
    return out


def run(args: argparse.Namespace) -> dict[str, Any]:
    work = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="medgest-fuzz-"))
    (work / "logs").mkdir(parents=True, exist_ok=True)
    record = work / "record.jsonl"
    procs = Procs(work / "logs")
    port = free_port()
    ep = f"tcp/127.0.0.1:{port}"
    py = sys.executable
    transport = ["--mode", "client", "--connect", ep, "--robot", ROBOT]
    procs.start("router", [py, "-m", "apps", "router", "--listen", ep])
    if not wait_for(lambda: accepts(port), 30, 0.1):
        raise SystemExit(f"the router did not start; see {work}/logs")
    motion = ["--set", "auto_activate=true", "--set", "backend=record", "--set", f"record_path={record}"]
    motion += ["--set", f"journal_dir={work}", "--set", "state_hz=10", "--set", f"rt_priority={args.rt_priority}"]
    try:
        for name in SERVICES:
            procs.start(name, [py, "-m", f"services.{name}", *transport, *(motion if name == "motion" else [])])
        with Bus(TransportConfig(mode="client", connect=[ep], robot=ROBOT), "bench") as bus:
            return _drive(bus, procs, record, args)
    finally:
        procs.stop_all([*SERVICES, "router"])


def _drive(bus: Bus, procs: Procs, record: Path, args: argparse.Namespace) -> dict[str, Any]:
    up = wait_for(lambda: set(SERVICES) <= set(alive_services(bus, 1.0).get(ROBOT, {})), 240, 1.0)
    if not up:
        raise SystemExit(f"services did not come up (dead: {procs.dead()})")
    watch = Watch(bus)
    states0 = watch.fresh(time.monotonic(), 30)
    period = 1.0 / args.rate
    # calm: valid gestures only, the control loop's baseline on this machine
    calm_from = time.time()
    for i in range(4):
        carrier(bus, f"fuzz-calm-{i}")
        time.sleep(2.0)
    time.sleep(2.0)
    calm = watch.fresh(time.monotonic())
    calm_to = time.time()
    # fuzz
    cases = all_cases(args.seed)
    fuzz_from = time.time()
    carriers = 0
    for i, case in enumerate(cases):
        bus.publish_raw(keys.key(ROBOT, case.stream), case.payload)
        if i % 25 == 24:
            carrier(bus, f"fuzz-carrier-{carriers}")
            carriers += 1
        time.sleep(period)
    bus.publish(keys.MOTION_COMMAND, MotionCommand(robot=ROBOT, command="activate"))
    # probes: each service still answers
    time.sleep(3.0)
    t = T_NOW + 10_000
    probe_audio = samples(1.5)
    bus.publish(
        keys.UTTERANCE,
        Utterance(
            robot=ROBOT,
            utterance_id="fuzz-probe",
            seq=0,
            text="Could you lift your arm for me, please?",
            t0=t,
            t1=t + 1.5,
            confidence=0.9,
            audio=probe_audio,
        ),
    )
    bus.publish(keys.LABEL, label("fuzz-probe", SpeechAct.NEITHER, t, t + 1.5))
    bus.publish(keys.LABEL, label("fuzz-probe-mimic", SpeechAct.INSTRUCTION, t, t + 1.5))
    carrier(bus, "fuzz-probe-motion")
    wait_for(lambda: {"fuzz-probe", "fuzz-probe-mimic", "fuzz-probe-motion"} <= set(watch.outcomes), 60, 0.2)
    wait_for(lambda: "fuzz-probe" in watch.gsd_labels, 10, 0.2)
    time.sleep(3.0)
    end = watch.fresh(time.monotonic())
    dead = [n for n in SERVICES if procs.procs[n].poll() is not None]
    with watch.lock:
        outcomes = {k: list(v) for k, v in watch.outcomes.items()}
        gsd_lat = [m.latency_ms for m in watch.gsd_labels.values()]
        answered = {
            "gsd_labelled_probe": "fuzz-probe" in watch.gsd_labels,
            "sgen_trajectory_for_probe": "fuzz-probe" in watch.sgen,
            "mimic_trajectory_for_probe": "fuzz-probe-mimic" in watch.mimic,
        }
    multi = {k: [o.status for o in v] for k, v in outcomes.items() if len(v) > 1}
    probes = {k: outcomes[k][0].status if k in outcomes else None for k in ("fuzz-probe", "fuzz-probe-mimic")}
    probes["fuzz-probe-motion"] = outcomes["fuzz-probe-motion"][0].status if "fuzz-probe-motion" in outcomes else None
    carriers_done = [f"fuzz-carrier-{i}" for i in range(carriers) if f"fuzz-carrier-{i}" in outcomes]
    m_calm, m_fuzz = motion_stats(record, calm_from, calm_to), motion_stats(record, fuzz_from, time.time())
    rejected = {s: counter(end, s, "rejected") - counter(states0, s, "rejected") for s in SERVICES}
    errors = {s: sum(counter(end, s, c) for c in ERROR_COUNTERS) for s in SERVICES}
    mimic_end = end.get("mimic")
    return {
        "tried": len(cases),
        "by_kind": {k: sum(c.kind == k for c in cases) for k in ("bytes", "field", "absurd")},
        "rate_per_s": args.rate,
        "rt_priority": args.rt_priority,
        "load_avg_after": [round(x, 2) for x in os.getloadavg()],
        "rejected": sum(rejected.values()),
        "rejected_by_service": rejected,
        "crashed": len(dead) + sum(errors.values()),
        "dead_services": dead,
        "handler_errors_by_service": errors,
        "limit_violations": sum(m[k] for m in (m_calm, m_fuzz) for k in ("position_violations", "velocity_violations")),
        "motion_calm": m_calm,
        "motion_fuzz": m_fuzz,
        "tick_gap_max_ms": {
            "calm": counter(calm, "motion", "tick_gap_max_ms"),
            "end": counter(end, "motion", "tick_gap_max_ms"),
        },
        # the arbiter's counter is a maximum since it started: the fuzz's own only when above the calm one
        "stall_p100_ms": max(0, counter(end, "motion", "tick_gap_max_ms") - int(DT * 1000)),
        "late_ticks": {
            "calm": counter(calm, "motion", "late_ticks"),
            "fuzz": counter(end, "motion", "late_ticks") - counter(calm, "motion", "late_ticks"),
        },
        "worker_busy_max_ms": {
            "motion_planner": counter(end, "motion", "plan_busy_max_ms"),
            "asr": counter(end, "asr", "busy_max_ms"),
            "mimic_label": counter(end, "mimic", "busy_max_ms"),
            "mimic_frame": counter(end, "mimic", "pose_max_ms"),
            "sgen": counter(end, "sgen", "busy_max_ms"),
            "gsd": round(max(gsd_lat), 1) if gsd_lat else None,
        },
        "carriers": {"sent": carriers, "answered": len(carriers_done)},
        "utterances_with_several_outcomes": multi,
        "probes": {**probes, **answered},
        "mimic_frames_out_of_line": mimic_end.info.get("frames_out_of_line") if mimic_end else None,
    }


def targets(r: dict[str, Any]) -> dict[str, bool]:
    """Issue 20's targets for the fuzz, each met or not."""
    busy = [v for v in r["worker_busy_max_ms"].values() if v is not None]
    return {
        "no_crash": r["crashed"] == 0,
        "no_limit_violation": r["limit_violations"] == 0,
        "stall_p100_le_40ms": r["stall_p100_ms"] <= 40,
        "no_worker_busy_over_1s": max(busy, default=0) <= 1000,
        "one_outcome_each": not r["utterances_with_several_outcomes"],
        "every_probe_answered": all(v in (True, "executed") for v in r["probes"].values()),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rate", type=float, default=40.0, help="cases per second")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=None)
    ap.add_argument("--keep", default=None, help="folder for the logs and the record file (default: a temp dir)")
    ap.add_argument("--rt-priority", type=int, default=0, help="the arbiter's control loop at SCHED_FIFO (needs root)")
    args = ap.parse_args()
    logging.basicConfig(level=logging.ERROR)  # this process hears the hostile messages too: no warning per one
    res = run(args)
    res["targets"] = targets(res)
    emit(res, args.out)
    sys.exit(0 if all(res["targets"].values()) else 1)


if __name__ == "__main__":
    main()
