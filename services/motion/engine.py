"""The arbiter's pure core: joins labels with trajectories, queues or pre-empts,
plays the safe plan tick by tick, and handles activate / estop / faults.

No bus and no backend here: ``Engine`` takes messages and ``now`` (monotonic
seconds) and returns what to send and what to publish, so every rule is unit-tested
with a fake clock. ``services.motion.controller`` runs it at 50 Hz against a backend.

Every label received ends in exactly one Outcome: executed (its motion finished
playing, including the blend back to rest or into the next gesture) or dropped with
a reason (inactive, estop, timed out, rejected, superseded, stale, backend fault, ...).

A gesture that would start more than ``max_lateness_s`` after its sentence was heard
(``on_utterance``, else its first label or trajectory; by this run or, journalled, the
previous one) is dropped as stale.

Planning happens off the control loop: a queued gesture's safety plan is made by
``planner`` (services.motion.planner; a worker thread in the service) and ``tick()``
starts it only once the plan is ready, adding the short blend from where the arm is.
A late tick never steps further than one nominal period at the velocity limit.

The ended utterances live in ``done`` (services.motion.journal): a Journal on disk makes
"exactly one outcome" hold across a restart of the arbiter; a gesture that was playing
when the previous run stopped gets its outcome (dropped, interrupted) at start and is
never played again.
"""

from __future__ import annotations

import logging
import time
from collections import Counter, deque
from dataclasses import dataclass
from typing import Literal

import numpy as np

from common.joints import REST_POSE, SAFE_POSE
from common.messages import Label, Outcome, Trajectory
from services.motion.jobs import Heard, Job, Pending, Playing, Source, TickOut, wanted_source
from services.motion.journal import Ended
from services.motion.planner import Planner, Ticket
from services.motion.safety import SafeTrajectory, SafetyConfig, SafetyError, make_safe, min_jerk, track, with_blend_in

log = logging.getLogger(__name__)
INTERRUPTED = "interrupted: the arbiter stopped while it played (not played again)"


@dataclass(frozen=True)
class EngineConfig:
    robot: str = "pepper1"
    unknown_policy: Literal["sgen", "rest"] = "sgen"
    join_timeout_s: float = 30.0
    orphan_ttl_s: float = 60.0
    overlap: Literal["queue", "preempt"] = "queue"
    blend_s: float = 0.4
    max_queue: int = 8
    max_duration_s: float = 120.0
    max_lateness_s: float = 0.0  #: > 0: a gesture starting later than this after its sentence is dropped
    heartbeat_timeout_s: float = 0.0  #: > 0: deadman, upstream must speak this often while moving
    stiffness_idle_s: float = 1.0
    dt: float = 0.02
    safety: SafetyConfig = SafetyConfig()


class Engine:
    def __init__(
        self,
        cfg: EngineConfig,
        active: bool = False,
        pose: np.ndarray | None = None,
        wall_offset: float | None = None,
        connected: bool = True,
        ended: Ended | None = None,
        planner: Planner | None = None,
    ):
        self.cfg = cfg
        self.active = active
        self.connected = connected  #: jobs wait in the queue until the backend is connected
        self.estop = False
        self.fault: str | None = None
        self.upstream_lost: str | None = None  #: watched services out of reach (None: all there)
        self.pose = np.clip(REST_POSE if pose is None else np.asarray(pose, float), cfg.safety.lower, cfg.safety.upper)
        self.stiff = False
        self.pending: dict[str, Pending] = {}
        self.done = (
            ended if ended is not None else Ended()
        )  #: utterances already answered (a Journal survives restarts)
        self.heard = Heard()  #: when each sentence was first heard (lateness counts from there)
        self.queue: deque[Job] = deque()
        self.planner = planner if planner is not None else Planner()
        self._tickets: dict[int, Ticket] = {}  #: id(job) -> its planning, for the jobs in the queue
        self.current: Playing | None = None
        self.fading: Playing | None = None
        self.fade_start = 0.0
        self.counters: Counter[str] = Counter()
        self.last_outcomes: deque[Outcome] = deque(maxlen=10)
        self.last_upstream = time.monotonic()
        self.last_tick: float | None = None
        self._vel = np.zeros_like(self.pose)  #: velocity of the stream sent (rad/s)
        self._target_prev: np.ndarray | None = None
        self.idle_since = 0.0
        self._wall = (time.time() - time.monotonic()) if wall_offset is None else wall_offset
        self._out = TickOut()
        for uid, wall in self.done.heard_times().items():  # heard by the previous run: lateness from then
            self.heard.note(uid, wall - self._wall)
        for uid in self.done.interrupted():  # cut short by the end of the previous run
            log.warning("%s was playing when the arbiter stopped: answered, not played again", uid)
            self._emit(
                Outcome(robot=cfg.robot, utterance_id=uid, status="dropped", reason=INTERRUPTED),
            )

    # -- inputs ----------------------------------------------------------------
    def on_utterance(self, uid: str, now: float, age_s: float = 0.0) -> None:
        """ASR published a sentence ``age_s`` ago (0 unless the bus says it is expired
        history): its gesture's lateness counts from then."""
        self.counters["utterances"] += 1
        self._hear(uid, now - age_s)

    def _hear(self, uid: str, now: float) -> None:
        """The first news of ``uid``: its gesture's lateness counts from now, and a
        restarted arbiter counts it from here too (journalled)."""
        if uid not in self.done and self.heard.note(uid, now):
            self.done.hear(uid, now + self._wall)

    def on_label(self, label: Label, now: float, age_s: float = 0.0) -> None:
        """A label, published ``age_s`` ago (see on_utterance)."""
        self.last_upstream = now
        uid = label.utterance_id
        self.counters["labels"] += 1
        p = self.pending.get(uid)
        if uid in self.done or (p is not None and p.label is not None) or self._in_flight(uid):
            self.counters["duplicate_labels"] += 1
            log.warning("duplicate label for %s ignored", uid)
            return
        if not self.active or self.estop:
            self._drop_label(label, None, "estop active" if self.estop else "inactive: send activate first")
            return
        if p is None:
            p = self.pending[uid] = Pending(first_seen=now)
        self._hear(uid, now - age_s)
        p.label, p.label_time = label, now
        self._try_join(uid, now)

    def on_trajectory(self, traj: Trajectory, now: float, age_s: float = 0.0) -> str | None:
        """Store a trajectory published ``age_s`` ago (see on_utterance); returns a
        rejection reason (the caller counts it) or None."""
        self.last_upstream = now
        self.counters[f"trajectories.{traj.source}"] += 1
        if traj.source not in ("mimic", "sgen"):
            return f"trajectory source {traj.source!r} is not mimic or sgen"
        uid = traj.utterance_id
        if uid in self.done or self._in_flight(uid):
            self.counters["late_trajectories"] += 1
            log.info("trajectory %s/%s arrived after its utterance was answered", uid, traj.source)
            return None
        p = self.pending.setdefault(uid, Pending(first_seen=now))
        self._hear(uid, now - age_s)
        p.trajs[traj.source] = (traj, now)
        self._try_join(uid, now)
        return None

    def on_command(self, command: str, now: float, reason: str = "") -> None:
        self.last_upstream = now
        self.counters[f"command.{command}"] += 1
        log.info("command %s %s", command, reason)
        if command == "estop":
            if not self.estop:
                self.estop = True
                self._stop_all("estop", now, keep_pose=True)
        elif command == "release":
            if self.estop:
                self.estop = False
                self.active = False  # a release never moves the robot: activate again
        elif command == "activate":
            if not self.estop:
                self.active = True
        elif command == "deactivate":
            if self.active:
                self.active = False
                self._stop_all("deactivated", now, keep_pose=False)
        self._out.changed = True

    def on_upstream(self, missing: list[str], now: float) -> None:
        """Watched upstream services went out of reach (a link cut, a crash): drop
        what is planned and go to the safe pose; when they are back, accept work again.
        One outage (one ``upstream_lost``, one stop) lasts from the first watched service
        gone until all are back: a cut that takes gsd, then sgen, then brings back gsd
        first is one loss, and a partial return does not restart the safe move."""
        lost = ", ".join(sorted(missing)) or None
        if lost == self.upstream_lost:
            return
        was, self.upstream_lost = self.upstream_lost, lost
        self._out.changed = True
        if lost is None:
            log.info("upstream back (%s): accepting gestures again", was)
            return
        if was is not None:  # the same outage: one more service gone, or some back but not all
            log.info("upstream still lost (%s, was %s)", lost, was)
            return
        self.counters["upstream_lost"] += 1  # one per outage: from the first service gone until all are back
        log.warning("upstream lost (%s): to the safe pose", lost)
        self._stop_all(f"upstream lost: {lost}", now, keep_pose=not self.active, target=SAFE_POSE)

    def on_backend_fault(self, reason: str, now: float) -> None:
        if self.fault is None:
            log.error("backend fault: %s", reason)
            self.counters["backend_faults"] += 1
        self.fault = reason
        self._stop_all(f"backend fault: {reason}", now, keep_pose=True)

    def on_backend_ok(self, measured: np.ndarray | None, now: float) -> None:
        """The backend answers again: go to the safe pose from where the robot is."""
        if self.fault is None:
            return
        self.fault = None
        self.connected = True
        if measured is not None and np.shape(measured) == self.pose.shape and np.all(np.isfinite(measured)):
            self.pose = np.clip(measured, self.cfg.safety.lower, self.cfg.safety.upper)
        if self.active:
            self._start_internal(SAFE_POSE, now)
        self._out.changed = True

    def set_measured(self, measured: np.ndarray | None) -> None:
        """Start from where the robot really is (called on connect, before any motion)."""
        self.connected = True
        if measured is not None and np.shape(measured) == self.pose.shape and np.all(np.isfinite(measured)):
            if self.current is None and self.fading is None:
                self.pose = np.clip(measured, self.cfg.safety.lower, self.cfg.safety.upper)

    def shutdown(self, now: float) -> None:
        """Answer everything still open: the service is stopping."""
        self._stop_all("service stopping", now, keep_pose=True)
        self.planner.close()
        for uid, p in list(self.pending.items()):
            del self.pending[uid]
            if p.label is not None:
                self._drop_label(p.label, wanted_source(p.label.label, self.cfg.unknown_policy), "service stopping")

    # -- joining ---------------------------------------------------------------
    def _try_join(self, uid: str, now: float) -> None:
        p = self.pending[uid]
        if p.label is None:
            return
        src = wanted_source(p.label.label, self.cfg.unknown_policy)
        heard = self.heard.first(uid, p.first_seen)
        if src == "rest":
            job = Job(p.label, "rest", np.zeros(1), REST_POSE[None, :].copy(), now, heard)
        elif src in p.trajs:
            tr = p.trajs[src][0]
            why = str(tr.info.get("reason", ""))[:160]
            note = f"{src} held the neutral pose: {why}" if why else ""
            job = Job(p.label, src, np.array(tr.times, float), np.array(tr.angles, float), now, heard, note)
        else:
            return
        del self.pending[uid]
        self._ready(job, now)

    def _ready(self, job: Job, now: float) -> None:
        self._out.changed = True
        if self.estop or not self.active or self.fault or self.upstream_lost:
            reason = (
                "estop active"
                if self.estop
                else "inactive"
                if not self.active
                else f"backend fault: {self.fault}"
                if self.fault
                else f"upstream lost: {self.upstream_lost}"
            )
            self._drop_label(job.label, job.source, reason)
            return
        if self._drop_stale(job, now):
            return
        if self.cfg.overlap == "preempt":
            for old in list(self.queue):
                self._drop_label(old.label, old.source, f"superseded by {job.label.utterance_id}")
            self.queue.clear()
            if self.current is not None and self.current.job is not None:
                self._finish(self.current, "dropped", f"superseded by {job.label.utterance_id}", now)
                self._switch(None, now)
        self.queue.append(job)
        self._tickets[id(job)] = self.planner.submit(lambda: self._plan(job))
        while len(self.queue) > self.cfg.max_queue:
            old = self.queue.popleft()
            self._drop_label(old.label, old.source, "superseded: queue full")

    # -- the tick ----------------------------------------------------------------
    def tick(self, now: float) -> TickOut:
        out, self._out = self._out, TickOut()
        self._note_gap(now)
        self._expire(now)
        self._expire_queue(now)
        self._cancel_unqueued()
        cur = self.current
        if (
            cur is not None
            and cur.job is not None
            and self.cfg.heartbeat_timeout_s > 0
            and now - self.last_upstream > self.cfg.heartbeat_timeout_s
        ):
            self._stop_all("upstream silent", now, keep_pose=False, target=SAFE_POSE)
        if self.estop or self.fault:  # halt: nothing is sent, the robot holds
            self.last_tick = now
            self._vel[:] = 0.0
            self._target_prev = None
            self._merge(out)
            return out
        cur = self.current
        if cur is not None:
            el = now - cur.t0
            switch = cur.job is not None and self._head_ready() and el >= cur.plan.main_end
            ended = el >= cur.plan.duration and (self._settled() or el >= cur.plan.duration + 1.0)
            if ended or switch or (cur.job is None and self._head_ready()):
                if cur.job is not None:
                    self._finish(cur, "executed", "", now)
                self._switch(None, now)
        while self.current is None and self._head_ready() and self.active and self.connected:
            self._start(self.queue.popleft(), now)
        settling = not self._settled()
        if self.current is not None or self.fading is not None or settling:
            out.command = self._command(now)
            if not self.stiff:
                self.stiff = out.stiffness = True
            self.idle_since = now
        else:
            self._vel[:] = 0.0
            self._target_prev = None
        if out.command is None and self.stiff and now - self.idle_since >= self.cfg.stiffness_idle_s:
            self.stiff, out.stiffness = False, False
            out.changed = True
        self.last_tick = now
        self._merge(out)
        return out

    def _merge(self, out: TickOut) -> None:
        extra, self._out = self._out, TickOut()
        out.outcomes += extra.outcomes
        out.sent += extra.sent
        out.changed = out.changed or extra.changed or bool(out.outcomes)
        if extra.stiffness is not None:
            out.stiffness = extra.stiffness

    def _command(self, now: float) -> np.ndarray:
        cur = self.current
        if cur is not None:
            q = cur.plan.sample(now - cur.t0)
        else:  # settling onto the last target
            q = self.pose if self._target_prev is None else self._target_prev
        if self.fading is not None:
            w = float(min_jerk(np.array((now - self.fade_start) / self.cfg.blend_s)))
            qf = self.fading.plan.sample(now - self.fading.t0)
            q = qf if cur is None else (1.0 - w) * qf + w * q
            # alone (what was to replace it was refused), it plays on to its end: rest
            if w >= 1.0 and (cur is not None or now - self.fading.t0 >= self.fading.plan.duration):
                self.fading = None
        # a late tick steps at most one nominal period's worth: the plan is caught up on later
        dt = self.cfg.dt if self.last_tick is None else min(max(now - self.last_tick, 0.0), self.cfg.dt)
        q = self._track(q, max(dt, 1e-4))
        if cur is not None:
            cur.sent_t.append(now - cur.t0)
            cur.sent_q.append(q.copy())
        return q

    def _settled(self) -> bool:
        return self._target_prev is None or (
            float(np.max(np.abs(self._target_prev - self.pose))) < 1e-6 and float(np.max(np.abs(self._vel))) < 1e-4
        )

    def _track(self, target: np.ndarray, dt: float) -> np.ndarray:
        v_ref = np.zeros_like(target) if self._target_prev is None else (target - self._target_prev) / dt
        self._target_prev = target.copy()
        q = track(self.pose, self._vel, target, v_ref, dt, self.cfg.safety)
        self._vel = (q - self.pose) / dt
        self.pose = q
        return q

    # -- planning ----------------------------------------------------------------
    def _plan(self, job: Job) -> SafeTrajectory:
        """The heavy part of a gesture's plan, on the planner (reads only the config)."""
        return make_safe(job.times, job.angles, self.cfg.safety, end_pose=REST_POSE)

    def _in_flight(self, uid: str) -> bool:
        """Joined already: queued or playing (its label must not start a second job)."""
        return (
            self.current is not None and self.current.job is not None and self.current.job.label.utterance_id == uid
        ) or any(j.label.utterance_id == uid for j in self.queue)

    def _head_ready(self) -> bool:
        return bool(self.queue) and self._tickets[id(self.queue[0])].done.is_set()

    def _cancel_unqueued(self) -> None:
        """Forget the planning of gestures that left the queue (dropped, superseded)."""
        if len(self._tickets) > len(self.queue):
            live = {id(j) for j in self.queue}
            for k in [k for k in self._tickets if k not in live]:
                self._tickets.pop(k).cancelled = True

    def _note_gap(self, now: float) -> None:
        """The longest time between two ticks, and the ticks later than 1.5 periods."""
        if self.last_tick is None:
            return
        gap_ms = int((now - self.last_tick) * 1000.0)
        if gap_ms > self.counters["tick_gap_max_ms"]:
            self.counters["tick_gap_max_ms"] = gap_ms
        if now - self.last_tick > 1.5 * self.cfg.dt:
            self.counters["late_ticks"] += 1
        self.counters["plan_busy_max_ms"] = int(self.planner.busy_max_s * 1000.0)

    def _start(self, job: Job, now: float) -> None:
        ticket = self._tickets.pop(id(job))
        if ticket.plan is None:
            self._drop_label(job.label, job.source, f"rejected input: {ticket.error}")
            return
        try:
            plan = with_blend_in(ticket.plan, self.pose, self.cfg.safety)
        except SafetyError as exc:
            self._drop_label(job.label, job.source, f"rejected input: {exc}")
            return
        if plan.duration > self.cfg.max_duration_s:
            self._drop_label(
                job.label, job.source, f"rejected input: {plan.duration:.1f} s after safety > max_duration_s"
            )
            return
        self.done.start(job.label.utterance_id)  # on disk: a crash from here on cuts it short
        self.current = Playing(job, plan, now, now + self._wall)
        self.counters["started"] += 1
        log.info(
            "start %s (%s, %.2f s planned, %.2f s after its sentence was heard)",
            job.label.utterance_id,
            job.source,
            plan.duration,
            now - job.heard,
        )
        self._out.changed = True

    def _start_internal(self, target: np.ndarray, now: float) -> None:
        """Move to ``target`` (safe pose, rest) from where the arm is, at once. No
        cross-fade from what played: the tracker carries the arm's velocity into the
        move within amax. A cross-fade multiplies two S-curves into one too steep at its
        end for the limits: from an arm held out the safe move overshot by 0.25 rad
        and settled 0.2 s later (tests/deploy/test_safe_move.py)."""
        plan = make_safe(np.zeros(1), np.asarray(target, float)[None, :], self.cfg.safety, start_pose=self.pose)
        self.current, self.fading = Playing(None, plan, now, now + self._wall), None

    def _switch(self, new: Playing | None, now: float) -> None:
        """Replace the current plan; a moving one fades out over blend_s."""
        if self.current is not None:
            self.fading, self.fade_start = self.current, now
        self.current = new

    def _stop_all(self, reason: str, now: float, keep_pose: bool, target: np.ndarray = REST_POSE) -> None:
        for job in list(self.queue):
            self._drop_label(job.label, job.source, reason)
        self.queue.clear()
        if self.current is not None and self.current.job is not None:
            self._finish(self.current, "dropped", reason, now)
        if keep_pose:  # halt: hold where we are, no fade
            self.current = self.fading = None
        else:
            self._start_internal(target, now)
        self._out.changed = True

    # -- outcomes ----------------------------------------------------------------
    def _expire_queue(self, now: float) -> None:
        """Drop the waiting gestures that would start too late, before the switch to
        the next is decided (if all are, the current one ends as if alone)."""
        for job in list(self.queue):
            if self._drop_stale(job, now):
                self.queue.remove(job)

    def _drop_stale(self, job: Job, now: float) -> bool:
        reason = job.stale(now, self.cfg.max_lateness_s)
        if reason:
            self.counters["stale"] += 1
            self._drop_label(job.label, job.source, reason)
        return reason is not None

    def _expire(self, now: float) -> None:
        for uid, p in list(self.pending.items()):
            if p.label is not None and now - p.label_time > self.cfg.join_timeout_s:
                del self.pending[uid]
                src = wanted_source(p.label.label, self.cfg.unknown_policy)
                self._drop_label(p.label, src, f"timed out: no {src} trajectory within {self.cfg.join_timeout_s:g} s")
            elif p.label is None and now - p.first_seen > self.cfg.orphan_ttl_s:
                del self.pending[uid]
                self.counters["orphan_trajectories"] += 1
                log.info("discarding trajectories for %s: no label within %g s", uid, self.cfg.orphan_ttl_s)

    def _drop_label(self, label: Label, source: Source | None, reason: str) -> None:
        log.warning("drop %s (%s): %s", label.utterance_id, label.label.value, reason)
        self._emit(
            Outcome(
                robot=self.cfg.robot,
                utterance_id=label.utterance_id,
                status="dropped",
                reason=reason,
                label=label.label,
                source=source,
            )
        )

    def _finish(self, p: Playing, status: str, reason: str, now: float) -> None:
        sent, outcome = p.result(self.cfg.robot, status, reason, now, self.cfg.overlap)
        if sent is not None:
            self._out.sent.append(sent)
        log.info("%s %s (%s) after %.2f s %s", status, outcome.utterance_id, outcome.source, outcome.duration_s, reason)
        self._emit(outcome)

    def _emit(self, o: Outcome) -> None:
        self.done.add(o.utterance_id)  # on disk before the outcome goes out
        self.heard.forget(o.utterance_id)
        self.counters[o.status] += 1
        self.last_outcomes.append(o)
        self._out.outcomes.append(o)
        self._out.changed = True

    # -- state -------------------------------------------------------------------
    @property
    def executing(self) -> str | None:
        return self.current.job.label.utterance_id if self.current is not None and self.current.job else None

    @property
    def queued(self) -> list[str]:
        return [j.label.utterance_id for j in self.queue]
