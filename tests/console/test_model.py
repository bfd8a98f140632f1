"""The console's state, fed with decoded messages: no network."""

import numpy as np
import pytest

from apps.console.model import ConsoleState
from common.joints import INDEX, REST_POSE, SAFE_POSE
from common.messages import CameraFrame, MotionCommand, ServiceState
from tests.console.helpers import label, outcome, state, utterance


@pytest.fixture
def cs() -> ConsoleState:
    return ConsoleState(["pepper1", "pepper2"], max_rows=10)


def test_an_utterance_gathers_its_label_and_outcome(cs):
    cs.on_message(utterance("u1", "Take a deep breath in for me", seq=3), 1.0)
    cs.on_message(label("u1", "INSTRUCTION", conf=0.9123), 1.1)
    rev, d = cs.delta(0)
    (row,) = d["robots"]["pepper1"]["utterances"]
    assert row["text"] == "Take a deep breath in for me" and row["seq"] == 3
    assert (row["label"], row["confidence"], row["backend"], row["path"], row["status"]) == (
        "INSTRUCTION",
        0.912,
        "embedded",
        "mimic",
        "labelled",
    )
    cs.on_message(outcome("u1", "dropped", "mimic", "stale: 16.0 s late"), 2.0)
    rev2, d2 = cs.delta(rev)
    (row,) = d2["robots"]["pepper1"]["utterances"]
    assert rev2 > rev and row["status"] == "dropped" and row["reason"] == "stale: 16.0 s late"
    assert row["latency_ms"] == 120.0
    assert "pepper2" not in d2["robots"]  # only what changed


def test_delta_since_the_last_revision_is_empty_and_rows_are_capped(cs):
    for i in range(15):
        cs.on_message(utterance(f"u{i}", seq=i), float(i))
    rev, d = cs.delta(0)
    assert [r["id"] for r in d["robots"]["pepper1"]["utterances"]] == [f"u{i}" for i in range(5, 15)]
    assert cs.delta(rev) == (rev, {"robots": {}})


def test_other_robots_are_ignored_and_all_counts_for_each(cs):
    cs.on_message(utterance("x", robot="pepper9"), 1.0)
    assert cs.delta(0)[1]["robots"]["pepper1"]["utterances"] == []
    cs.on_message(ServiceState(robot="all", service="gsd", counters={"rejected": 2}, last_reject="bad"), 1.0)
    d = cs.delta(0)[1]["robots"]
    assert d["pepper1"]["services"]["gsd"]["rejected"] == 2 and d["pepper2"]["services"]["gsd"]["rejected"] == 2


def test_a_service_that_drops_is_warned_about_until_it_is_back(cs):
    cs.on_alive("pepper1", "motion", "a1", True, 1.0)
    assert cs.delta(0)[1]["robots"]["pepper1"]["services"]["motion"]["alive"]
    cs.on_alive("pepper1", "motion", "a1", False, 5.0)
    svc = cs.delta(0)[1]["robots"]["pepper1"]["services"]["motion"]
    assert not svc["alive"] and svc["lost_at"] == 5.0
    cs.on_alive("pepper1", "motion", "a2", True, 6.0)
    svc = cs.delta(0)[1]["robots"]["pepper1"]["services"]["motion"]
    assert svc["alive"] and svc["lost_at"] is None


def test_arbiter_state_figure_and_last_command(cs):
    cs.on_message(state(active=True, pose=SAFE_POSE, upstream_lost=1, executed=4), 10.0)
    cs.on_message(MotionCommand(robot="pepper1", command="deactivate", reason="cli"), 10.5)
    a = cs.delta(0)[1]["robots"]["pepper1"]["arbiter"]
    assert a["mode"] == "active" and a["at_safe_pose"] and not a["at_rest"]
    assert a["upstream_lost"] == 1 and a["executed"] == 4
    assert a["last_command"]["command"] == "deactivate"
    rev = cs.rev
    pose = REST_POSE.copy()
    pose[INDEX["LShoulderPitch"]] = 0.2
    cs.on_message(state(active=True, estop=True, pose=pose), 10.6)
    d = cs.delta(rev)[1]["robots"]["pepper1"]
    assert d["arbiter"]["mode"] == "e-stopped"
    assert d["figure"]["pose"][INDEX["LShoulderPitch"]] == 0.2 and set(d["figure"]) >= {"front", "side"}


def test_an_unchanged_state_costs_an_update_a_second_at_most(cs):
    cs.on_message(state(), 10.0)
    rev = cs.rev
    cs.on_message(state(), 10.2)
    assert cs.delta(rev)[1]["robots"] == {}
    cs.on_message(state(), 11.1)
    assert "arbiter" in cs.delta(rev)[1]["robots"]["pepper1"]


def test_motion_service_state_brings_the_watchdog_fault(cs):
    cs.on_message(state(), 1.0)
    info = {"fault": "control loop stalled 0.4 s", "backend_faults": 1}
    cs.on_message(ServiceState(robot="pepper1", service="motion", info=info), 1.1)
    a = cs.delta(0)[1]["robots"]["pepper1"]["arbiter"]
    assert a["fault"] == "control loop stalled 0.4 s" and a["backend_faults"] == 1
    cs.on_message(state(estop=True), 1.2)  # the next MotionState keeps it
    assert cs.delta(0)[1]["robots"]["pepper1"]["arbiter"]["fault"] == "control loop stalled 0.4 s"


def test_commands_confirmed_by_state_and_refused_by_time(cs):
    cs.on_message(state(active=True), 1.0)
    rec = cs.command_sent("pepper1", "estop", "console", 1.0, "c1")
    assert rec.status == "pending"
    cs.on_message(state(active=True, estop=True), 1.1)
    assert rec.status == "confirmed"
    act = cs.command_sent("pepper1", "activate", "console", 2.0)
    cs.tick(2.5)
    assert act.status == "pending"
    cs.tick(4.1)
    assert act.status == "refused" and "no motion arbiter" in act.detail
    d = cs.delta(0)[1]
    assert d["security"]["refused_commands"] == 1
    assert [c["status"] for c in d["robots"]["pepper1"]["commands"]] == ["confirmed", "refused"]


def test_only_the_newest_camera_frame_is_encoded(cs):
    img = np.zeros((16, 16, 3), np.uint8)
    for seq in range(3):
        cs.on_message(CameraFrame(robot="pepper1", seq=seq, t=1.0 + seq, image=img), 1.0)
    seen = []
    assert cs.encode_frames(lambda a: seen.append(a.shape) or b"jpg", 5.0)
    assert seen == [(16, 16, 3)]
    rev, frames = cs.frames(0)
    assert [(r, meta["seq"], jpeg) for r, meta, jpeg in frames] == [("pepper1", 2, b"jpg")]
    assert "camera" not in cs.delta(0)[1]["robots"]["pepper1"]  # frames travel on their own
    assert cs.frames(rev) == (rev, [])
    assert not cs.encode_frames(lambda a: b"", 6.0)


def test_listeners_are_told_and_counts_show_on_every_page(cs):
    calls = []
    cs.add_listener(lambda: calls.append(1))
    cs.count("malformed_messages", "message is not JSON")
    rev, d = cs.delta(0)
    assert calls and d["security"]["malformed_messages"] == 1 and d["notices"][-1]["message"] == "message is not JSON"
    cs.reset()
    assert cs.delta(0)[1]["robots"]["pepper1"]["utterances"] == []
    with pytest.raises(ValueError):
        ConsoleState([])
