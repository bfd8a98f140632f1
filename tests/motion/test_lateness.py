"""Stale gestures: one that would start more than max_lateness_s after its sentence was
heard is dropped with a reason, never played late (engine on an injected clock, and
the arbiter on the bus)."""

import threading
import time

import numpy as np
import pytest
from pydantic import ValidationError

from common import keys
from common.bus import Bus, TransportConfig
from common.messages import MotionState, Outcome, Trajectory
from services.motion.config import Settings
from services.motion.engine import Engine, EngineConfig
from services.motion.node import run
from tests.conftest import Collector, wait_matched
from tests.motion.helpers import label, traj, utterance

DT = 0.02


def _engine(max_lateness_s: float, **kw) -> Engine:
    return Engine(EngineConfig(max_lateness_s=max_lateness_s, **kw), active=True, wall_offset=0.0)


def _run(e: Engine, t: float, seconds: float) -> tuple[float, list]:
    outs = []
    end = t + seconds
    while t < end:
        t += DT
        outs.append(e.tick(t))
    return t, outs


def _ends(outs) -> list[tuple[str, str, str]]:
    return [(o.utterance_id, o.status, o.reason) for out in outs for o in out.outcomes]


def test_expired_history_counts_from_when_it_was_published_and_ends_stale_once():
    """A restarted arbiter offered a label and trajectory the bus says were published 25 s
    ago (past their window): one outcome, stale, and the robot never moves; the same
    pair arriving live plays."""
    e = _engine(15.0)
    t = 500.0
    e.on_label(label("old", "NEITHER"), t, age_s=25.0)
    e.on_trajectory(traj("old", "sgen"), t, age_s=25.0)
    e.on_label(label("live", "NEITHER"), t)
    e.on_trajectory(traj("live", "sgen"), t)
    t, outs = _run(e, t, 4.0)
    ends = {uid: (status, reason) for uid, status, reason in _ends(outs)}
    assert ends["old"][0] == "dropped" and ends["old"][1].startswith("stale:") and "25.0 s" in ends["old"][1]
    assert ends["live"][0] == "executed"
    assert len(_ends(outs)) == 2 and e.counters["started"] == 1


def test_sentence_labelled_long_after_it_was_heard_is_dropped_as_stale_not_played():
    """Heard during a cut, labelled after the return: too late. Labelled in time: played."""
    e = _engine(10.0)
    t = 100.0
    e.on_utterance("cut", t)
    e.on_utterance("fresh", t + 25.0)
    t += 30.0  # the link is back: both labels and trajectories arrive now
    for uid in ("cut", "fresh"):
        e.on_label(label(uid, "NEITHER"), t)
        e.on_trajectory(traj(uid, "sgen"), t)
    assert e.queued == ["fresh"]  # the stale one never waits in the queue
    t, outs = _run(e, t, 4.0)
    (cut, fresh) = _ends(outs) if _ends(outs)[0][0] == "cut" else _ends(outs)[::-1]
    assert cut[1] == "dropped" and cut[2].startswith("stale:") and "30.0 s" in cut[2] and "max_lateness_s 10" in cut[2]
    assert fresh[1] == "executed"
    assert e.counters["stale"] == 1 and e.counters["executed"] == 1
    assert e.counters["started"] == 1  # only the fresh one moved the robot
    assert [o.utterance_id for o in e.last_outcomes if o.reason.startswith("stale")] == ["cut"]


def test_queued_gestures_that_would_start_too_late_are_dropped_while_they_wait():
    """Eight sentences queued at once behind 2 s gestures: those that would start more than
    5 s after being heard end dropped as stale, the others execute in order, every one ends
    exactly once, and the last one played still ends at rest."""
    e = _engine(5.0, max_queue=8)
    t = 10.0
    uids = [f"q{i}" for i in range(8)]
    for uid in uids:
        e.on_utterance(uid, t)
        e.on_label(label(uid, "NEITHER"), t)
        e.on_trajectory(traj(uid, "sgen", duration=2.0), t)
    t, outs = _run(e, t, 20.0)
    ends = _ends(outs)
    assert sorted(u for u, _, _ in ends) == uids  # each exactly once
    executed = [u for u, s, _ in ends if s == "executed"]
    stale = [u for u, s, r in ends if s == "dropped" and r.startswith("stale:")]
    assert executed == uids[: len(executed)] and stale == uids[len(executed) :]
    assert 1 < len(executed) < 8  # some played, the rest would have started > 5 s late
    assert len(executed) + len(stale) == 8
    assert e.counters["stale"] == len(stale) and not e.queued and e.executing is None
    from common.joints import REST_POSE

    np.testing.assert_allclose(e.pose, REST_POSE, atol=1e-6)


def test_without_the_utterance_lateness_counts_from_the_first_label_or_trajectory():
    e = _engine(10.0)
    t = 0.0
    e.on_trajectory(traj("s", "sgen"), t)  # sgen answers from the utterance, before the label
    t, _ = _run(e, t, 12.0)
    e.on_label(label("s", "NEITHER"), t)
    ((uid, status, reason),) = _ends([e.tick(t + DT)])
    assert (uid, status) == ("s", "dropped") and reason.startswith("stale:")
    e.on_label(label("n", "NEITHER"), t)  # no utterance, no earlier trajectory: counts from its label
    t, _ = _run(e, t, 8.0)
    e.on_trajectory(traj("n", "sgen"), t)
    t, outs = _run(e, t, 3.0)
    assert _ends(outs) == [("n", "executed", "")]


def test_zero_turns_lateness_off_and_bad_values_are_refused():
    e = _engine(0.0)
    e.on_utterance("old", 0.0)
    e.on_label(label("old", "NEITHER"), 3600.0)
    e.on_trajectory(traj("old", "sgen"), 3600.0)
    _, outs = _run(e, 3600.0, 3.0)
    assert _ends(outs) == [("old", "executed", "")]
    assert Settings().max_lateness_s > 0 and Settings(max_lateness_s=0).engine_config("p").max_lateness_s == 0
    for bad in (-1.0, float("inf"), float("nan"), "soon"):
        with pytest.raises(ValidationError, match="max_lateness_s"):
            Settings(max_lateness_s=bad)


def test_an_utterance_after_its_outcome_is_not_remembered():
    e = _engine(10.0)
    e.on_label(label("x", "NEITHER"), 0.0)
    e.on_trajectory(traj("x", "sgen"), 0.0)
    _run(e, 0.0, 3.0)
    e.on_utterance("x", 3.0)  # late duplicate from history: nothing is kept for it
    assert e.heard.first("x", 1e9) == 1e9


def test_arbiter_on_the_bus_drops_a_gesture_labelled_too_long_after_its_utterance(endpoint):
    a = Bus(TransportConfig(listen=[endpoint]), "motion")
    b = Bus(TransportConfig(connect=[endpoint]), "test")
    stop = threading.Event()
    with a, b:
        states, outcomes, sent = Collector(), Collector(), Collector()
        b.subscribe(keys.MOTION_STATE, MotionState, states)
        b.subscribe(keys.MOTION_OUTCOME, Outcome, outcomes)
        b.subscribe(keys.MOTION_SENT, Trajectory, sent)
        settings = Settings(
            auto_activate=True, state_hz=20, max_lateness_s=0.5, backend="record", record_path="/dev/null"
        )
        th = threading.Thread(target=run, args=(settings, a, stop), daemon=True)
        th.start()
        for stream in (keys.UTTERANCE, keys.LABEL, keys.SGEN_TRAJECTORY):
            wait_matched(b, keys.key("pepper1", stream))
        b.publish(keys.UTTERANCE, utterance("late"))

        def state_after(cond, timeout=10.0):
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline:
                if states.items and cond(states.items[-1]):
                    return states.items[-1]
                states.wait_for(len(states.items) + 1, 1)
            return None

        heard = state_after(lambda s: s.counters.get("utterances", 0) >= 1)
        assert heard is not None
        # the arbiter's own states show time passing: 0.7 s after it heard the sentence
        assert state_after(lambda s: s.stamp >= heard.stamp + 0.7) is not None
        b.publish(keys.LABEL, label("late", "NEITHER"))
        b.publish(keys.SGEN_TRAJECTORY, traj("late", "sgen"))
        (o,) = outcomes.wait_for(1, 10)
        assert o.utterance_id == "late" and o.status == "dropped" and o.reason.startswith("stale:")
        st = state_after(lambda s: s.counters.get("stale", 0) >= 1)
        assert st is not None and st.counters["stale"] == 1 and st.executing is None
        assert any(x.utterance_id == "late" and x.reason.startswith("stale") for x in st.last_outcomes)
        b.publish(keys.LABEL, label("now", "NEITHER"))  # labelled at once: played
        b.publish(keys.SGEN_TRAJECTORY, traj("now", "sgen"))
        got = outcomes.wait_for(2, 10)
        assert (got[1].utterance_id, got[1].status) == ("now", "executed")
        assert [s.utterance_id for s in sent.wait_for(1, 5)] == ["now"]  # nothing was sent for the stale one
        stop.set()
        th.join(10)
