"""Losing a watched upstream service sends the robot to the safe pose; its return resumes work."""

import threading
import time

import numpy as np

from common import keys
from common.bus import Bus, TransportConfig
from common.joints import SAFE_POSE
from common.messages import MotionState, Outcome
from services.motion.config import Settings
from services.motion.engine import Engine
from services.motion.node import run
from tests.conftest import Collector, wait_matched
from tests.motion.helpers import label, traj


def _engine():
    return Engine(Settings(auto_activate=True).engine_config("pepper1"), active=True)


def _play(engine, t0, seconds):
    t, outs = t0, []
    while t < t0 + seconds:
        outs.append(engine.tick(t))
        t += engine.cfg.dt
    return t, outs


def test_engine_drops_the_gesture_goes_to_safe_pose_and_resumes():
    e = _engine()
    e.on_label(label("a", "NEITHER"), 0.0)
    e.on_trajectory(traj("a", "sgen", duration=3.0), 0.0)
    t, _ = _play(e, 0.0, 1.0)
    assert e.executing == "a"
    e.on_upstream(["gsd"], t)
    t, outs = _play(e, t, 3.0)
    dropped = [o for out in outs for o in out.outcomes]
    assert [(o.utterance_id, o.status) for o in dropped] == [("a", "dropped")]
    assert "upstream lost: gsd" in dropped[0].reason
    np.testing.assert_allclose(e.pose, np.clip(SAFE_POSE, e.cfg.safety.lower, e.cfg.safety.upper), atol=1e-3)
    e.on_label(label("b", "NEITHER"), t)  # while lost: answered at once, never played
    e.on_trajectory(traj("b", "sgen"), t)
    t, outs = _play(e, t, 0.1)
    assert [(o.utterance_id, o.status) for out in outs for o in out.outcomes] == [("b", "dropped")]
    e.on_upstream([], t)
    e.on_label(label("c", "NEITHER"), t)
    e.on_trajectory(traj("c", "sgen"), t)
    t, outs = _play(e, t, 4.0)
    assert [(o.utterance_id, o.status) for out in outs for o in out.outcomes] == [("c", "executed")]


def test_one_cut_is_one_loss_and_a_partial_return_does_not_restart_the_safe_move():
    """A cut takes gsd, then sgen (two liveliness changes), and brings them back one at a
    time: one upstream loss, one stop, one safe move; work resumes only when all are back."""
    e = _engine()
    e.on_label(label("a", "NEITHER"), 0.0)
    e.on_trajectory(traj("a", "sgen", duration=3.0), 0.0)
    t, _ = _play(e, 0.0, 1.0)
    e.on_upstream(["gsd"], t)
    move = e.current
    assert move is not None and move.job is None  # the safe move
    t, outs = _play(e, t, 0.1)
    e.on_upstream(["gsd", "sgen"], t)
    assert e.current is move  # not restarted
    t, outs2 = _play(e, t, 0.1)
    e.on_upstream(["sgen"], t)  # gsd back, sgen not yet
    assert e.current is move and e.upstream_lost == "sgen"
    e.on_label(label("b", "NEITHER"), t)  # still lost: answered at once, never played
    e.on_trajectory(traj("b", "sgen"), t)
    t, outs3 = _play(e, t, 3.0)
    got = [(o.utterance_id, o.status, o.reason) for out in outs + outs2 + outs3 for o in out.outcomes]
    assert got == [("a", "dropped", "upstream lost: gsd"), ("b", "dropped", "upstream lost: sgen")]
    assert e.counters["upstream_lost"] == 1
    np.testing.assert_allclose(e.pose, np.clip(SAFE_POSE, e.cfg.safety.lower, e.cfg.safety.upper), atol=1e-3)
    e.on_upstream([], t)
    assert e.upstream_lost is None
    e.on_label(label("c", "NEITHER"), t)
    e.on_trajectory(traj("c", "sgen"), t)
    t, outs = _play(e, t, 4.0)
    assert [(o.utterance_id, o.status) for out in outs for o in out.outcomes] == [("c", "executed")]
    e.on_upstream(["sgen"], t)  # a second outage is a second loss
    assert e.counters["upstream_lost"] == 2


def test_arbiter_watches_liveliness_of_services_it_has_seen(endpoint):
    a = Bus(TransportConfig(listen=[endpoint]), "motion")
    b = Bus(TransportConfig(connect=[endpoint]), "test")
    gsd = Bus(TransportConfig(connect=[endpoint]), "gsd")
    stop = threading.Event()
    with a, b, gsd:
        states, outcomes = Collector(), Collector()
        b.subscribe(keys.MOTION_STATE, MotionState, states)
        b.subscribe(keys.MOTION_OUTCOME, Outcome, outcomes)
        settings = Settings(
            auto_activate=True, state_hz=20, watch_services=["gsd", "sgen"], backend="record", record_path="/dev/null"
        )
        th = threading.Thread(target=run, args=(settings, a, stop), daemon=True)
        th.start()
        wait_matched(b, keys.key("pepper1", keys.LABEL))
        gsd.announce()  # sgen never appears: an unseen service is no loss
        b.publish(keys.LABEL, label("x", "NEITHER"))
        b.publish(keys.SGEN_TRAJECTORY, traj("x", "sgen", duration=4.0))
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and (not states.items or states.items[-1].executing != "x"):
            states.wait_for(len(states.items) + 1, 1)
        assert states.items[-1].executing == "x"
        t_lost = time.monotonic()
        gsd.close()
        (o,) = outcomes.wait_for(1, 10)
        assert o.status == "dropped" and "upstream lost: gsd" in o.reason
        assert time.monotonic() - t_lost < 1.0
        safe = np.clip(
            SAFE_POSE, settings.engine_config("pepper1").safety.lower, settings.engine_config("pepper1").safety.upper
        )
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and not np.allclose(states.items[-1].pose, safe, atol=1e-2):
            states.wait_for(len(states.items) + 1, 1)
        assert np.allclose(states.items[-1].pose, safe, atol=1e-2)
        stop.set()
        th.join(10)
