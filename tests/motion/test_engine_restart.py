"""A crash of the arbiter mid-gesture: every utterance gets exactly one outcome across
the restart, no gesture that had started plays again, and lateness counts from when a
sentence was first heard, before the crash (in-process, then kill -9 of a real arbiter
process with its history re-delivered by the bus, back after 1 s and 25 s)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from apps.demo.procs import wait_for
from common import keys
from common.bus import Bus, TransportConfig
from common.messages import MotionState, Outcome
from common.presence import alive_services
from services.motion.engine import INTERRUPTED, Engine, EngineConfig
from services.motion.journal import Journal
from tests.conftest import Collector, free_port
from tests.motion.helpers import label, traj

DT = 0.02
REPO = Path(__file__).resolve().parents[2]


def test_a_gesture_cut_short_by_a_crash_is_answered_once_and_never_played_again(tmp_path):
    path = tmp_path / "motion-pepper1.ended"
    first = Engine(EngineConfig(), active=True, ended=Journal(path))
    now = 100.0
    for uid in ("done", "cut"):
        first.on_label(label(uid), now)
        first.on_trajectory(traj(uid, duration=1.0), now)
    outs = []
    while first.executing != "cut":
        now += DT
        outs += first.tick(now).outcomes
    for _ in range(10):
        now += DT
        first.tick(now)
    assert [(o.utterance_id, o.status) for o in outs] == [("done", "executed")]
    # the process dies here: no shutdown, no outcome for "cut"
    again = Engine(EngineConfig(), active=True, ended=Journal(path))
    assert again.done.interrupted() == []
    for uid in ("done", "cut"):  # both re-delivered from the bus's history
        again.on_label(label(uid), 0.0)
        again.on_trajectory(traj(uid), 0.0)
    t, sent, got = 0.0, 0, []
    for _ in range(200):
        t += DT
        out = again.tick(t)
        got += out.outcomes
        sent += out.command is not None
    assert [(o.utterance_id, o.status, o.reason) for o in got] == [("cut", "dropped", INTERRUPTED)]
    assert sent == 0 and again.counters["duplicate_labels"] == 2 and again.counters["started"] == 0
    third = Engine(EngineConfig(), active=True, ended=Journal(path))
    assert not third.done.interrupted() and not third.tick(0.0).outcomes  # answered once, for good


def test_a_sentence_heard_before_a_restart_is_late_from_when_it_was_first_heard(tmp_path):
    path = tmp_path / "motion-pepper1.ended"
    cfg = EngineConfig(max_lateness_s=15.0)
    first = Engine(cfg, active=True, ended=Journal(path), wall_offset=1e9)
    first.on_utterance("old", 100.0)  # heard at unix 1e9 + 100
    first.on_utterance("new", 118.0)
    first.on_utterance("new", 119.0)  # heard again: the first time counts
    # killed at 1e9 + 120, back at 1e9 + 125 (its monotonic clock starts at 0 again)
    again = Engine(cfg, active=True, ended=Journal(path), wall_offset=1e9 + 125.0)
    for uid in ("old", "new"):  # the bus's history brings them back, with their labels
        again.on_utterance(uid, 0.1)
        again.on_label(label(uid), 0.1)
        again.on_trajectory(traj(uid), 0.1)
    t, got = 0.1, []
    for _ in range(300):
        t += DT
        got += again.tick(t).outcomes
    assert [(o.utterance_id, o.status, o.reason[:40]) for o in got] == [
        ("old", "dropped", "stale: would start 25.1 s after its sent"),
        ("new", "executed", ""),
    ]
    third = Journal(path)
    assert third.heard_times() == {}  # both ended: nothing left to count from


def _motion(ep: str, work: Path, log: Path) -> subprocess.Popen:
    argv = [sys.executable, "-m", "services.motion", "--mode", "client", "--connect", ep, "--robot", "pepper1"]
    argv += ["--set", "auto_activate=true", "--set", "backend=record", "--set", f"record_path={work / 'rec.jsonl'}"]
    argv += ["--set", f"journal_dir={work}", "--set", "state_hz=20"]
    with log.open("wb") as fh:
        return subprocess.Popen(argv, stdout=fh, stderr=subprocess.STDOUT, cwd=REPO, env=dict(os.environ))


def _wait(pred, timeout: float) -> bool:
    return wait_for(pred, timeout, step=0.05)


@pytest.mark.slow
@pytest.mark.parametrize("down_s", [1.0, 25.0])
def test_kill_9_of_the_arbiter_mid_gesture_gives_one_outcome_each_and_no_replay(tmp_path, down_s):
    port = free_port()
    ep = f"tcp/127.0.0.1:{port}"
    procs: list[subprocess.Popen] = []
    try:
        with Bus(TransportConfig(mode="router", listen=[ep]), "test") as bus:  # the hub, with the history
            outcomes, states = Collector(), Collector()
            bus.subscribe(keys.MOTION_OUTCOME, Outcome, outcomes)
            bus.subscribe(keys.MOTION_STATE, MotionState, states)
            procs.append(_motion(ep, tmp_path, tmp_path / "run1.log"))
            assert _wait(lambda: "motion" in alive_services(bus, 0.5).get("pepper1", {}), 60)
            uids = [f"k{i}" for i in range(4)]
            for uid in uids:  # 2 s each: k0 plays, k1..k3 wait
                bus.publish(keys.SGEN_TRAJECTORY, traj(uid, "sgen", duration=2.0))
                bus.publish(keys.LABEL, label(uid, "NEITHER"))
            assert _wait(lambda: any(s.executing == "k1" for s in states.items), 30)
            procs[-1].send_signal(signal.SIGKILL)  # mid-gesture k1
            procs[-1].wait(10)
            time.sleep(down_s)
            procs.append(_motion(ep, tmp_path, tmp_path / "run2.log"))
            assert _wait(lambda: {o.utterance_id for o in outcomes.items} >= set(uids), 60)
            bus.publish(keys.SGEN_TRAJECTORY, traj("k-after", "sgen", duration=1.0))
            bus.publish(keys.LABEL, label("k-after", "NEITHER"))
            assert _wait(lambda: "k-after" in {o.utterance_id for o in outcomes.items}, 30)
            time.sleep(1.0)  # a second outcome for any of them would come by now
            got = [(o.utterance_id, o.status, o.reason) for o in outcomes.items]
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()
    by_uid: dict[str, list] = {}
    for uid, status, reason in got:
        by_uid.setdefault(uid, []).append((status, reason))
    assert all(len(v) == 1 for v in by_uid.values()), by_uid  # exactly one outcome each
    assert by_uid["k0"] == [("executed", "")] and by_uid["k1"] == [("dropped", INTERRUPTED)]
    assert by_uid["k-after"] == [("executed", "")]
    # k2, k3 waited in the queue: played after a short outage, too late (stale) after a long one
    late = {by_uid[u][0][0] for u in ("k2", "k3")}
    assert late == ({"executed"} if down_s < 10 else {"dropped"})
    if down_s >= 10:
        assert all(by_uid[u][0][1].startswith("stale") for u in ("k2", "k3"))
    logs = (tmp_path / "run1.log").read_text(errors="replace") + (tmp_path / "run2.log").read_text(errors="replace")
    starts = {u: logs.count(f"start {u} (") for u in [*uids, "k-after"]}
    assert starts["k0"] == 1 and starts["k1"] == 1  # neither played again after the restart
    assert all(n <= 1 for n in starts.values()), starts
