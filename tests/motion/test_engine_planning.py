"""Safety planning off the control loop: the tick only swaps in a ready plan, and no
tick, however late, steps beyond the velocity bound of one period."""

import threading
import time

import numpy as np
import pytest

import services.motion.engine as engine_mod
import services.motion.safety as safety_mod
from common.joints import REST_POSE, VMAX
from services.motion.engine import Engine, EngineConfig
from services.motion.planner import Planner, Ticket
from services.motion.safety import make_safe, violations, with_blend_in
from tests.motion.helpers import label, traj

DT = 0.02


class GatedPlanner(Planner):
    """The real worker thread, which begins each plan only once ``gate`` is open."""

    def __init__(self) -> None:
        super().__init__(threaded=True)
        self.gate = threading.Event()
        self.gate.set()
        self.began = threading.Event()  #: the worker has begun a plan

    def _run(self, t: Ticket) -> None:
        self.began.set()
        self.gate.wait(10)
        super()._run(t)


@pytest.fixture
def planner():
    p = GatedPlanner()
    yield p
    p.gate.set()
    p.close()


@pytest.fixture
def planned_sizes(monkeypatch):
    """(thread name, input frames) of every make_safe call."""
    calls: list[tuple[str, int]] = []

    def counting(times, angles, *a, **kw):
        calls.append((threading.current_thread().name, len(angles)))
        return make_safe(times, angles, *a, **kw)

    monkeypatch.setattr(engine_mod, "make_safe", counting)
    monkeypatch.setattr(safety_mod, "make_safe", counting)
    return calls


def make(planner: Planner, **kw) -> tuple[Engine, list[float]]:
    clock = [1000.0]
    return Engine(EngineConfig(**kw), active=True, wall_offset=time.time() - clock[0], planner=planner), clock


def big(uid: str, frames: int = 6000):
    t = np.arange(frames) * DT
    a = np.tile(REST_POSE, (frames, 1))
    a[:, 2] = 0.6 * np.sin(t * 2.0)
    a[:, 6] = -0.6 * np.sin(t * 1.5)
    return traj(uid).model_copy(update={"times": t, "angles": a})


def steps_ok(commands: list[np.ndarray], e: Engine) -> None:
    q = np.array(commands)
    sc = e.cfg.safety
    assert np.all(q >= sc.lower - 1e-12) and np.all(q <= sc.upper + 1e-12)
    assert np.all(np.abs(np.diff(q, axis=0)) <= sc.vmax * DT + 1e-9)


def test_a_6000_frame_trajectory_is_planned_on_the_worker_while_ticks_go_on(planner, planned_sizes):
    e, clock = make(planner, max_duration_s=180.0)
    e.on_label(label("a"), clock[0])
    e.on_trajectory(traj("a", duration=3.0), clock[0])
    assert e._tickets[id(e.queue[0])].done.wait(10)
    e.tick(clock[0])
    assert e.executing == "a"
    planner.gate.clear()  # from now on the worker holds each plan until the gate opens
    sent: list[np.ndarray] = []
    for _ in range(20):
        clock[0] += DT
        out = e.tick(clock[0])
        if out.command is not None:
            sent.append(out.command)
    e.on_label(label("b"), clock[0])
    e.on_trajectory(big("b"), clock[0])
    ticket = e._tickets[id(e.queue[0])]
    for _ in range(250):  # 5 s of ticks while the worker holds the plan: "a" plays on and ends at rest
        clock[0] += DT
        out = e.tick(clock[0])
        assert e.queued == ["b"] and not ticket.done.is_set()
        if out.command is not None:
            sent.append(out.command)
    assert e.executing is None and [(o.utterance_id, o.status) for o in e.last_outcomes] == [("a", "executed")]
    assert all(n == 1 for name, n in planned_sizes if name != "motion-planner")  # the tick planned blends only
    planner.gate.set()
    assert ticket.done.wait(10)
    assert ("motion-planner", 6000) in planned_sizes
    for _ in range(50):
        clock[0] += DT
        out = e.tick(clock[0])
        if out.command is not None:
            sent.append(out.command)
    assert e.executing == "b"
    steps_ok(sent, e)
    assert e.counters["plan_busy_max_ms"] >= 0 and planner.planned == 2


def test_late_ticks_never_step_beyond_one_period_at_the_velocity_limit():
    e, clock = make(Planner())
    t = np.linspace(0.0, 0.6, 31)
    a = np.tile(REST_POSE, (31, 1))
    a[:, 2] = np.where(t < 0.3, -1.5, 1.5)  # far and fast: the stream runs at the velocity limit
    e.on_label(label("f"), clock[0])
    e.on_trajectory(traj("f").model_copy(update={"times": t, "angles": a}), clock[0])
    gaps = [DT, DT, 3 * DT, DT, 5 * DT, 2.5 * DT, DT, 10 * DT]
    sent: list[np.ndarray] = []
    fast = 0
    for i in range(2000):
        clock[0] += gaps[i % len(gaps)]
        out = e.tick(clock[0])
        if out.command is not None:
            if len(sent) and np.max(np.abs(out.command - sent[-1]) / (e.cfg.safety.vmax * DT)) > 0.99:
                fast += 1
            sent.append(out.command)
        if e.last_outcomes:
            break
    (o,) = e.last_outcomes
    assert o.status == "executed" and fast > 10  # it did run at the limit, late ticks included
    steps_ok(sent, e)
    assert e.counters["late_ticks"] > 0 and e.counters["tick_gap_max_ms"] == int(10 * DT * 1000)


def test_a_plan_that_fails_is_refused_in_turn_and_the_worker_plans_on(planner, monkeypatch):
    real = Engine._plan

    def plan(self, job):
        if job.label.utterance_id == "bad":
            raise RuntimeError("a bug")
        return real(self, job)

    monkeypatch.setattr(Engine, "_plan", plan)
    e, clock = make(planner)
    for uid in ("bad", "good"):
        e.on_label(label(uid), clock[0])
        e.on_trajectory(traj(uid), clock[0])
    for tk in list(e._tickets.values()):
        assert tk.done.wait(10)
    outs = []
    for _ in range(400):
        clock[0] += DT
        outs += e.tick(clock[0]).outcomes
        if len(outs) == 2:
            break
    assert [(o.utterance_id, o.status, o.reason) for o in outs] == [
        ("bad", "dropped", "rejected input: planning failed: RuntimeError"),
        ("good", "executed", ""),
    ]


def test_superseded_gestures_are_not_planned(planner):
    e, clock = make(planner, overlap="preempt")
    planner.gate.clear()
    tickets = []
    for uid in ("p1", "p2", "p3"):
        e.on_label(label(uid), clock[0])
        e.on_trajectory(traj(uid), clock[0])
        tickets.append(e._tickets[id(e.queue[-1])])
        assert planner.began.wait(10)
        clock[0] += DT
        e.tick(clock[0])
    planner.gate.set()
    assert all(t.done.wait(10) for t in tickets)
    # p1 was already with the worker when superseded; p2 waited and is skipped
    assert [t.cancelled for t in tickets] == [True, True, False] and tickets[1].error == "cancelled"
    assert planner.planned == 2


def test_blend_in_from_anywhere_keeps_the_limits():
    rng = np.random.default_rng(3)
    sc = safety_mod.SafetyConfig()
    t = np.arange(200) * 0.05
    a = REST_POSE + 0.4 * np.sin(t[:, None] * rng.uniform(0.5, 3.0, 12))
    main = make_safe(t, a, sc, end_pose=REST_POSE)
    for _ in range(20):
        start = rng.uniform(sc.lower, sc.upper)
        plan = with_blend_in(main, start, sc)
        np.testing.assert_allclose(plan.angles[0], start)
        assert plan.main_start > 0 and plan.duration == pytest.approx(plan.main_start + main.duration)
        bad = violations(plan.times, plan.angles, sc.lower - 1e-9, sc.upper + 1e-9, VMAX, sc.amax * (1 + 1e-4))
        assert not any(bad.values()), bad
    assert with_blend_in(main, main.angles[0], sc) is main


def test_a_label_repeated_while_its_gesture_waits_or_plays_gets_no_second_outcome():
    e, clock = make(Planner())
    for uid in ("a", "b"):
        e.on_label(label(uid), clock[0])
        e.on_trajectory(traj(uid, duration=2.0), clock[0])
    outs = []
    for i in range(3000):
        clock[0] += DT
        if i in (5, 60):  # "a" playing, "b" queued: both labels (and trajectories) come again
            for uid in ("a", "b"):
                e.on_label(label(uid), clock[0])
                e.on_trajectory(traj(uid), clock[0])
        outs += e.tick(clock[0]).outcomes
    assert sorted((o.utterance_id, o.status) for o in outs) == [("a", "executed"), ("b", "executed")]
    assert e.counters["duplicate_labels"] == 4 and not e.pending
