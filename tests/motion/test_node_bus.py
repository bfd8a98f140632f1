"""The arbiter as a bus service: two real zenoh peers on 127.0.0.1."""

import threading
import time

import msgpack
import numpy as np
import pytest

from common import keys
from common.codec import _pack_default
from common.messages import MotionCommand, MotionState, Outcome, Trajectory
from services.motion.config import Settings
from services.motion.node import run
from tests.conftest import Collector, wait_matched
from tests.motion.helpers import label, traj


@pytest.fixture
def service(bus_pair):
    a, b = bus_pair
    stop = threading.Event()
    settings = Settings(auto_activate=True, state_hz=20)
    th = threading.Thread(target=run, args=(settings, a, stop), daemon=True)
    th.start()
    outcomes, sent, states = Collector(), Collector(), Collector()
    b.subscribe(keys.MOTION_OUTCOME, Outcome, outcomes)
    b.subscribe(keys.MOTION_SENT, Trajectory, sent)
    b.subscribe(keys.MOTION_STATE, MotionState, states)
    for stream in (keys.LABEL, keys.MIMIC_TRAJECTORY, keys.SGEN_TRAJECTORY, keys.MOTION_COMMAND):
        wait_matched(b, keys.key("pepper1", stream))
    assert states.wait_for(1, 10)
    yield b, outcomes, sent, states
    stop.set()
    th.join(10)
    assert not th.is_alive()


def test_label_and_trajectory_in_outcome_and_sent_out(service):
    b, outcomes, sent, states = service
    b.publish(keys.SGEN_TRAJECTORY, traj("n1", "sgen"))
    b.publish(keys.LABEL, label("n1", "NEITHER"))
    b.publish(keys.LABEL, label("c1", "CONSENT"))
    b.publish(keys.MIMIC_TRAJECTORY, traj("c1", "mimic"))
    got = outcomes.wait_for(2, 20)
    # different keys: arrival order between them is not fixed
    assert sorted((o.utterance_id, o.status, o.source) for o in got) == [
        ("c1", "executed", "mimic"),
        ("n1", "executed", "sgen"),
    ]
    assert all(o.latency_ms is not None and o.latency_ms >= 0 for o in got)
    s = sent.wait_for(2, 5)
    assert [x.utterance_id for x in s] == [o.utterance_id for o in got] and s[0].info["t_start"] > 0
    assert s[0].angles.shape[1] == 12 and len(s[0].times) > 10


def test_malformed_input_rejected_counted_and_nothing_moves(service):
    b, outcomes, sent, states = service
    b.publish_raw(keys.key("pepper1", keys.LABEL), b"\x00not msgpack")
    bad = {
        "_type": "Trajectory",
        "schema_version": 1,
        "robot": "pepper1",
        "stamp": time.time(),
        "utterance_id": "m1",
        "source": "mimic",
        "times": np.arange(3.0),
        "angles": np.zeros((3, 5)),
        "joint_names": list(traj("m1").joint_names),
        "info": {},
    }
    b.publish_raw(keys.key("pepper1", keys.MIMIC_TRAJECTORY), msgpack.packb(bad, default=_pack_default))
    nan = dict(bad, angles=np.full((3, 12), np.nan))
    b.publish_raw(keys.key("pepper1", keys.MIMIC_TRAJECTORY), msgpack.packb(nan, default=_pack_default))
    b.publish(keys.MIMIC_TRAJECTORY, traj("m1", "sgen"))  # valid message, wrong key for its source
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        st = states.items[-1]
        if st.counters.get("rejected", 0) >= 4:
            break
        states.wait_for(len(states.items) + 1, 1)
    st = states.items[-1]
    assert st.counters["rejected"] >= 4
    assert st.executing is None and st.queued == []
    assert outcomes.items == [] and sent.items == []
    b.publish(keys.MOTION_COMMAND, MotionCommand(robot="pepper1", command="estop"))
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and not states.items[-1].estop:
        states.wait_for(len(states.items) + 1, 1)
    assert states.items[-1].estop
    b.publish(keys.LABEL, label("m2", "CONSENT"))
    (o,) = outcomes.wait_for(1, 10)
    assert o.utterance_id == "m2" and o.status == "dropped" and o.reason == "estop active"


def test_an_outcome_goes_out_only_after_its_id_is_fsynced_and_never_from_the_control_loop(
    bus_pair, tmp_path, monkeypatch
):
    import os

    a, b = bus_pair
    path = tmp_path / "motion-pepper1.ended"
    fsyncs: list[tuple[str, str]] = []  # (thread, journal content at that fsync)
    real_fsync = os.fsync

    def fsync(fd: int) -> None:
        real_fsync(fd)
        fsyncs.append((threading.current_thread().name, path.read_text() if path.exists() else ""))

    monkeypatch.setattr(os, "fsync", fsync)
    durable_when_heard: list[bool] = []

    def on_outcome(o: Outcome) -> None:
        durable_when_heard.append(any(o.utterance_id in text.splitlines() for _, text in fsyncs))

    b.subscribe(keys.MOTION_OUTCOME, Outcome, on_outcome)
    stop = threading.Event()
    settings = Settings(auto_activate=True, state_hz=20, journal_dir=str(tmp_path), join_timeout_s=2.0)
    th = threading.Thread(target=run, args=(settings, a, stop), daemon=True)
    th.start()
    try:
        wait_matched(b, keys.key("pepper1", keys.LABEL))
        b.publish(keys.SGEN_TRAJECTORY, traj("j1", "sgen"))
        b.publish(keys.LABEL, label("j1", "NEITHER"))
        b.publish(keys.LABEL, label("j2", "CONSENT"))  # no mimic trajectory comes: dropped later
        deadline = time.monotonic() + 30
        while len(durable_when_heard) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
    finally:
        stop.set()
        th.join(10)
    assert durable_when_heard == [True, True]
    assert fsyncs and all(name != "motion-control" for name, _ in fsyncs)
