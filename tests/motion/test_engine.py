import time

import numpy as np
import pytest

from common.joints import REST_POSE, SAFE_POSE, VMAX
from services.motion.engine import Engine, EngineConfig
from services.motion.safety import SafetyConfig
from tests.motion.helpers import label, traj

DT = 0.02


class Clock:
    def __init__(self) -> None:
        self.t = 1000.0


def run_until(e: Engine, clock: Clock, cond, max_s: float = 30.0):
    outs = []
    end = clock.t + max_s
    while clock.t < end:
        clock.t += DT
        outs.append(e.tick(clock.t))
        if cond(outs):
            break
    return outs


def outcomes(outs):
    return [o for out in outs for o in out.outcomes]


def commands(outs):
    return np.array([out.command for out in outs if out.command is not None])


def engine(**kw) -> tuple[Engine, Clock]:
    c = Clock()
    return Engine(EngineConfig(**kw), active=True, wall_offset=time.time() - c.t), c


def done(n):
    return lambda outs: len(outcomes(outs)) >= n


@pytest.mark.parametrize("label_first", [True, False])
def test_join_either_order_executes_and_publishes_sent(label_first):
    e, c = engine()
    stamp = time.time()
    if label_first:
        e.on_label(label("u1", "CONSENT", stamp), c.t)
        e.on_trajectory(traj("u1", "sgen"), c.t)  # not the one CONSENT calls for
        e.on_trajectory(traj("u1", "mimic"), c.t)
    else:
        e.on_trajectory(traj("u1", "mimic"), c.t)
        e.on_label(label("u1", "CONSENT", stamp), c.t)
    outs = run_until(e, c, done(1))
    (o,) = outcomes(outs)
    assert o.status == "executed" and o.source == "mimic" and o.label.value == "CONSENT"
    assert 0 <= o.latency_ms < 1000 and o.duration_s >= 1.0
    (sent,) = [s for out in outs for s in out.sent]
    assert sent.utterance_id == "u1" and sent.source == "mimic" and abs(sent.info["t_start"] - stamp) < 1.0
    q = commands(outs)
    assert np.all(np.abs(np.diff(q, axis=0)) <= VMAX * 0.9 * DT + 1e-9)
    np.testing.assert_allclose(q[-1], REST_POSE, atol=1e-9)


def test_label_routing_and_unknown_policy():
    e, c = engine(unknown_policy="rest")
    e.on_label(label("a", "NEITHER"), c.t)
    e.on_trajectory(traj("a", "mimic"), c.t)
    e.on_trajectory(traj("a", "sgen"), c.t)
    e.on_label(label("b", "UNKNOWN"), c.t)
    outs = run_until(e, c, done(2))
    got = {o.utterance_id: o for o in outcomes(outs)}
    assert got["a"].source == "sgen" and got["a"].status == "executed"
    assert got["b"].source == "rest" and got["b"].status == "executed"


def test_deadline_drops_with_reason():
    e, c = engine(join_timeout_s=0.5)
    e.on_label(label("late", "INSTRUCTION"), c.t)
    outs = run_until(e, c, done(1), max_s=2)
    (o,) = outcomes(outs)
    assert o.status == "dropped" and "timed out" in o.reason and o.source == "mimic"
    assert commands(outs).size == 0
    e.on_trajectory(traj("late", "mimic"), c.t)  # too late: ignored, no second outcome
    assert outcomes(run_until(e, c, lambda o: False, max_s=1)) == []
    assert e.counters["late_trajectories"] == 1


def test_inactive_moves_nothing_and_answers_every_label():
    e, c = engine()
    e.active = False
    e.on_trajectory(traj("x"), c.t)
    e.on_label(label("x"), c.t)
    outs = run_until(e, c, lambda o: False, max_s=1)
    (o,) = outcomes(outs)
    assert o.status == "dropped" and "inactive" in o.reason
    assert commands(outs).size == 0
    e.on_command("activate", c.t)
    e.on_label(label("y"), c.t)
    e.on_trajectory(traj("y"), c.t)
    assert outcomes(run_until(e, c, done(1)))[0].status == "executed"


def test_queue_plays_in_order_without_returning_to_rest_between():
    e, c = engine()
    for uid in ("q1", "q2"):
        e.on_label(label(uid), c.t)
        e.on_trajectory(traj(uid, duration=1.0), c.t)
    assert e.executing is None and e.queued == ["q1", "q2"]
    outs = run_until(e, c, done(2))
    o1, o2 = outcomes(outs)
    assert (o1.utterance_id, o1.status, o2.utterance_id, o2.status) == ("q1", "executed", "q2", "executed")
    q = commands(outs)
    assert np.all(np.abs(np.diff(q, axis=0)) <= VMAX * 0.9 * DT + 1e-9)


def test_preempt_supersedes_with_a_smooth_blend():
    e, c = engine(overlap="preempt")
    e.on_label(label("p1"), c.t)
    e.on_trajectory(traj("p1", duration=3.0), c.t)
    outs = run_until(e, c, lambda o: False, max_s=1.0)
    e.on_label(label("p2"), c.t)
    e.on_trajectory(traj("p2", duration=1.0), c.t)
    outs += run_until(e, c, done(2))
    o1, o2 = outcomes(outs)
    assert o1.utterance_id == "p1" and o1.status == "dropped" and "superseded by p2" in o1.reason
    assert o2.utterance_id == "p2" and o2.status == "executed"
    q = commands(outs)
    v = np.diff(q, axis=0) / DT
    assert np.all(np.abs(v) <= VMAX * 0.9 + 1e-6)
    amax = e.cfg.safety.amax
    assert np.all(np.abs(np.diff(v, axis=0)) / DT <= amax * (1 + 1e-6))  # no step in velocity at the switch


def test_estop_halts_at_once_and_needs_release_and_activate():
    e, c = engine()
    e.on_label(label("s1"), c.t)
    e.on_trajectory(traj("s1", duration=3.0), c.t)
    run_until(e, c, lambda o: False, max_s=0.5)
    e.on_command("estop", c.t)
    outs = run_until(e, c, lambda o: False, max_s=1.0)
    assert commands(outs).size == 0
    (o,) = outcomes(outs)
    assert o.status == "dropped" and o.reason == "estop"
    e.on_command("activate", c.t)  # refused while estopped
    assert e.estop and e.active
    e.on_label(label("s2"), c.t)
    assert outcomes(run_until(e, c, lambda o: False, max_s=0.1))[0].reason == "estop active"
    e.on_command("release", c.t)
    assert not e.estop and not e.active
    e.on_command("activate", c.t)
    e.on_label(label("s3"), c.t)
    e.on_trajectory(traj("s3"), c.t)
    assert outcomes(run_until(e, c, done(1)))[0].status == "executed"


def test_deadman_goes_to_safe_pose_within_half_a_second():
    e, c = engine(heartbeat_timeout_s=0.3)
    e.on_label(label("h1"), c.t)
    e.on_trajectory(traj("h1", duration=5.0), c.t)
    silent_from = c.t
    outs = run_until(e, c, done(1), max_s=2.0)
    (o,) = outcomes(outs)
    assert o.reason == "upstream silent" and c.t - silent_from <= 0.5
    outs = run_until(e, c, lambda o: False, max_s=4.0)
    np.testing.assert_allclose(
        commands(outs)[-1], np.clip(SAFE_POSE, e.cfg.safety.lower, e.cfg.safety.upper), atol=1e-6
    )


def test_backend_fault_drops_and_recovers_to_safe_pose():
    e, c = engine()
    e.on_label(label("f1"), c.t)
    e.on_trajectory(traj("f1"), c.t)
    run_until(e, c, lambda o: False, max_s=0.2)
    e.on_backend_fault("timeout", c.t)
    outs = run_until(e, c, lambda o: False, max_s=0.2)
    assert outcomes(outs)[0].reason.startswith("backend fault") and commands(outs).size == 0
    e.on_backend_ok(REST_POSE, c.t)
    outs = run_until(e, c, lambda o: False, max_s=3.0)
    np.testing.assert_allclose(
        commands(outs)[-1], np.clip(SAFE_POSE, e.cfg.safety.lower, e.cfg.safety.upper), atol=1e-6
    )


def test_stiffness_on_while_moving_only():
    e, c = engine(stiffness_idle_s=0.5)
    e.on_label(label("k"), c.t)
    e.on_trajectory(traj("k"), c.t)
    outs = run_until(e, c, done(1))
    outs += run_until(e, c, lambda o: False, max_s=1.5)
    changes = [out.stiffness for out in outs if out.stiffness is not None]
    assert changes == [True, False]


def test_duplicate_label_gets_no_second_outcome_and_shutdown_answers_all():
    e, c = engine()
    e.on_label(label("d"), c.t)
    e.on_label(label("d"), c.t)
    e.on_label(label("e"), c.t)
    e.on_trajectory(traj("e"), c.t)
    run_until(e, c, lambda o: False, max_s=0.2)
    e.shutdown(c.t)
    out = e.tick(c.t + DT)
    assert sorted((o.utterance_id, o.reason) for o in out.outcomes) == [
        ("d", "service stopping"),
        ("e", "service stopping"),
    ]
    assert e.counters["duplicate_labels"] == 1


def test_rejected_source_and_impossible_plan():
    e, c = engine(max_duration_s=1.0, safety=SafetyConfig())
    assert e.on_trajectory(traj("r", "mimic").model_copy(update={"source": "rest"}), c.t)
    e.on_label(label("r2"), c.t)
    e.on_trajectory(traj("r2", duration=3.0), c.t)
    (o,) = outcomes(run_until(e, c, done(1)))
    assert o.status == "dropped" and o.reason.startswith("rejected input")


def test_coarse_keyframes_are_streamed_within_velocity_and_acceleration_limits():
    e, c = engine()
    t = np.arange(0, 4.01, 0.4)  # every 12th frame of a 30 fps clip: sharp corners
    a = np.tile(REST_POSE, (len(t), 1))
    a[:, 2] = np.where(np.arange(len(t)) % 2, -0.5, 1.0)
    a[:, 11] = np.where(np.arange(len(t)) % 2, 0.4, -0.2)
    tr = traj("k").model_copy(update={"times": t, "angles": a})
    e.on_label(label("k"), c.t)
    e.on_trajectory(tr, c.t)
    outs = run_until(e, c, done(1))
    (sent,) = [s for out in outs for s in out.sent]
    v = np.diff(sent.angles, axis=0) / np.diff(sent.times)[:, None]
    acc = np.abs(np.diff(v, axis=0)) / DT
    assert np.all(np.abs(v) <= VMAX * 0.9 + 1e-6)
    assert np.all(acc <= e.cfg.safety.amax * (1 + 1e-6))
    assert np.min(sent.angles[:, 2]) < -0.4 and np.max(sent.angles[:, 2]) > 0.9  # targets still reached (nearly)
    np.testing.assert_allclose(sent.angles[-1], REST_POSE, atol=1e-6)


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from hypothesis.extra import numpy as hnp  # noqa: E402


@settings(max_examples=25, deadline=None)
@given(
    st.integers(1, 30).flatmap(
        lambda n: st.tuples(
            hnp.arrays(np.float64, (n, 12), elements=st.floats(-3, 3)),
            st.floats(0.01, 0.2),
            st.sampled_from(["queue", "preempt"]),
        )
    )
)
def test_stream_sent_stays_within_velocity_and_acceleration_limits(case):
    angles, dt_frame, overlap = case
    e, c = engine(overlap=overlap, max_duration_s=30.0)
    times = np.arange(len(angles)) * dt_frame
    for uid in ("s1", "s2"):
        e.on_label(label(uid), c.t)
        e.on_trajectory(traj(uid).model_copy(update={"times": times, "angles": angles}), c.t)
        run_until(e, c, lambda o: False, max_s=0.3)
    outs = run_until(e, c, lambda o: e.executing is None and not e.queued and e._settled(), max_s=60)
    q = commands(outs)
    sc = e.cfg.safety
    assert np.all(q >= sc.lower - 1e-12) and np.all(q <= sc.upper + 1e-12)
    v = np.diff(q, axis=0) / DT
    assert np.all(np.abs(v) <= sc.vmax + 1e-9)
    assert np.all(np.abs(np.diff(v, axis=0)) / DT <= sc.amax * (1 + 1e-6) + 1e-6)


def test_a_gesture_refused_at_the_switch_leaves_the_previous_one_to_end_at_rest():
    e, c = engine(max_duration_s=5.0)
    q = REST_POSE.copy()
    q[[2, 6]] = 0.2  # both arms held out: the gesture's end blends a long way back to rest
    e.on_label(label("a"), c.t)
    e.on_trajectory(traj("a").model_copy(update={"times": np.array([0.0, 2.0]), "angles": np.stack([q, q])}), c.t)
    e.on_label(label("b"), c.t)
    e.on_trajectory(traj("b", duration=6.0), c.t)  # refused when it would start: too long after safety
    outs = run_until(e, c, lambda o: False, max_s=8.0)
    assert [(o.utterance_id, o.status) for o in outcomes(outs)] == [("a", "executed"), ("b", "dropped")]
    np.testing.assert_allclose(e.pose, REST_POSE, atol=1e-6)
    assert e.current is None and e.fading is None and e._settled()


def test_a_mimic_gesture_with_nobody_in_view_says_what_ran():
    e, c = engine()
    blind = traj("u1", "mimic").model_copy(update={"info": {"reason": "no person in the window"}})
    e.on_label(label("u1", "INSTRUCTION"), c.t)
    e.on_trajectory(blind, c.t)
    e.on_label(label("u2", "INSTRUCTION"), c.t)
    e.on_trajectory(traj("u2", "mimic"), c.t)
    first, second = outcomes(run_until(e, c, done(2)))
    assert first.status == "executed" and first.reason == "mimic held the neutral pose: no person in the window"
    assert second.status == "executed" and second.reason == ""
