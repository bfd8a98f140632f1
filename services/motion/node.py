"""The motion arbiter on the bus. CONTRACT:

Reads (robot = --robot):
- ``keys.UTTERANCE`` (asr/utterance): Utterance, only its id and when it arrived: a
  gesture's lateness counts from then (the arbiter's own clock, no other host's)
- ``keys.LABEL`` (medgest/<robot>/gsd/label): Label
- ``keys.MIMIC_TRAJECTORY`` (mimic/trajectory): Trajectory, source "mimic"
- ``keys.SGEN_TRAJECTORY`` (sgen/trajectory): Trajectory, source "sgen"
- ``keys.MOTION_COMMAND`` (motion/command): MotionCommand activate | deactivate | estop | release
Writes:
- ``keys.MOTION_OUTCOME``: Outcome, exactly one per label received (executed when its
  motion finished playing, or dropped with a reason); latency_ms = motion start -
  label.utterance_stamp
- ``keys.MOTION_SENT``: Trajectory (same utterance_id and source) of the angles actually
  sent, times from 0, info {"t_start": unix time, "status", "reason", "safety": report}
  -- published just before the utterance's Outcome
- ``keys.MOTION_STATE``: MotionState at ``state_hz`` and on every change
- ServiceState on medgest/<robot>/state/motion (StatePublisher)
Settings: services/motion/config.py (backend, auto_activate, unknown_policy, join_timeout_s,
overlap, blend_s, max_lateness_s, heartbeat_timeout_s, control_hz, margin, vel_scale,
accel_per_s, ...).
With ``max_lateness_s`` > 0 (default 15 s), a gesture that would start more than that
after its sentence was heard (the Utterance's arrival; else its first label or
trajectory; journalled, so a restart does not reset it) is dropped with reason
"stale: ...", when joined or while it waits in the queue, and counted in
MotionState.counters["stale"]: sentences said during a link cut are labelled after the
return, and their gestures would come too late for the listener.
15 s is about three sentences; gestures start within 1 s of being heard in normal
speech, and 3 s after a classifier restart (tests/deploy/test_pipeline_hosts.py).
With ``watch_services`` set, losing one of them (seen once, then its liveliness gone:
a crash or a link cut past the lease) drops what is planned and sends the robot to
the safe pose; gestures are accepted again when all are back (one outage, one
``upstream_lost`` in the counters, however many of them come and go meanwhile).
Every ended utterance id is appended to a journal, ``motion-<robot>.ended`` in
``journal_dir`` (default $MEDGEST_STATE_DIR or ~/.local/state/medgest), fsync'd by the
publishing thread (never the 50 Hz loop) before its Outcome goes out; a restarted
arbiter reads it back and ignores labels and trajectories of those utterances, so
history re-delivered after a crash is never performed again; a gesture is marked there
when it starts, and one cut short by a crash is answered at the next start (dropped,
"interrupted: ...") and not played again.
Safety planning runs on a worker thread (services.motion.planner), never in the 50 Hz
tick; MotionState.counters carry ``plan_busy_max_ms`` (its longest plan),
``tick_gap_max_ms`` and ``late_ticks`` (ticks more than 1.5 periods apart).
With ``speech`` set (espeak | utterance in the simulator, naoqi | naoqi-animated on Pepper),
the robot says each sentence as its gesture starts, the trajectory fitted to the speech's
duration within the limits (services/motion/speech.py); the Outcome then carries
speech_start, gesture_start (unix s) and speech_offset_ms.
Nothing moves before ``activate`` (or ``--set auto_activate=true``); estop halts at
once and needs ``release`` then ``activate``. A trajectory whose source does not match
its key, or that the safety stage refuses, is rejected and counted; nothing moves for it.
"""

from __future__ import annotations

import logging
import queue
import threading
import time

from common import keys
from common.bus import Bus
from common.messages import Label, MotionCommand, MotionState, Trajectory, Utterance
from common.presence import Presence
from common.service import StatePublisher
from services.motion import backends
from services.motion.config import Settings
from services.motion.controller import Controller
from services.motion.engine import Engine, TickOut
from services.motion.journal import Ended, Journal
from services.motion.planner import Planner
from services.motion.speech import SpeechSync, speaker_from_settings

log = logging.getLogger(__name__)


def state_message(engine: Engine, backend: str, extra: dict[str, int]) -> MotionState:
    counters = {k: int(v) for k, v in engine.counters.items()}
    counters.update(extra)
    return MotionState(
        robot=engine.cfg.robot,
        active=engine.active,
        estop=engine.estop,
        backend=backend,
        pose=engine.pose.copy(),
        executing=engine.executing,
        queued=engine.queued,
        counters=counters,
        last_outcomes=list(engine.last_outcomes),
    )


def watch_upstream(bus: Bus, services: list[str], ctl: Controller) -> Presence | None:
    """Tell the engine which watched services are missing -- only those seen once, so
    starting the arbiter before the others is not a loss."""
    if not services:
        return None
    seen: set[str] = set()
    lock = threading.Lock()
    presence: Presence

    def changed(svc: str, up: bool) -> None:
        with lock:
            if up:
                seen.add(svc)
            missing = [s for s in presence.missing() if s in seen]
        ctl.on_upstream(missing)

    presence = Presence(bus, services, on_change=changed)
    presence.start()
    return presence


def speech_sync(settings: Settings, engine: Engine) -> SpeechSync | None:
    speaker = speaker_from_settings(settings)
    return None if speaker is None else SpeechSync(speaker, engine.cfg.safety)


def run(settings: Settings, bus: Bus, stop: threading.Event) -> None:
    robot = bus.robot
    ended = Journal(settings.journal_path(robot)) if settings.journal else Ended()
    engine = Engine(
        settings.engine_config(robot), active=settings.auto_activate, ended=ended, planner=Planner(threaded=True)
    )
    backend = backends.create(settings.backend, settings)
    outq: queue.Queue[TickOut] = queue.Queue()
    ctl = Controller(
        engine,
        backend,
        outq.put,
        connect_timeout_s=settings.connect_timeout_s,
        watchdog_s=settings.watchdog_s,
        reconnect_s=settings.reconnect_s,
        rt_priority=settings.rt_priority,
        speech=speech_sync(settings, engine),
    )

    def on_traj(stream: str, expected: str):
        def handler(msg: Trajectory, age_s: float = 0.0) -> None:
            if msg.source != expected:
                bus.reject(stream, f"source {msg.source!r} on the {expected} key")
                return
            reason = ctl.on_trajectory(msg, age_s)
            if reason:
                bus.reject(stream, reason)

        return handler

    # history past its window (common.bus on_expired) still gets its one outcome: its
    # lateness counts from when it was published, so it ends "stale", never plays
    bus.subscribe(keys.UTTERANCE, Utterance, ctl.on_utterance, on_expired=ctl.on_utterance)
    bus.subscribe(keys.LABEL, Label, ctl.on_label, on_expired=ctl.on_label)
    for stream, source in ((keys.MIMIC_TRAJECTORY, "mimic"), (keys.SGEN_TRAJECTORY, "sgen")):
        h = on_traj(stream, source)
        bus.subscribe(stream, Trajectory, h, on_expired=h)
    bus.subscribe(keys.MOTION_COMMAND, MotionCommand, ctl.on_command)

    def extra() -> dict:
        with ctl.lock:
            return {
                "backend": backend.name,
                "active": engine.active,
                "estop": engine.estop,
                "fault": engine.fault or "",
                "executing": engine.executing or "",
                **dict(engine.counters),
            }

    def publish(out: TickOut) -> None:
        ended.sync()  # the ids of these outcomes (and the gestures started) on disk first
        for sent in out.sent:
            bus.publish(keys.MOTION_SENT, sent)
        for outcome in out.outcomes:
            bus.publish(keys.MOTION_OUTCOME, outcome)

    StatePublisher(bus, extra=extra).start(stop)
    presence = watch_upstream(bus, settings.watch_services, ctl)
    threads = ctl.start(stop)
    period = 1.0 / settings.state_hz
    last_state = 0.0
    log.info("motion arbiter up: backend %s, %s, active=%s", backend.name, settings.overlap, engine.active)
    try:
        while not stop.is_set() or not outq.empty():
            try:
                out: TickOut | None = outq.get(timeout=period)
            except queue.Empty:
                out = None
            if out is not None:
                publish(out)
            now = time.monotonic()
            if (out is not None and out.changed) or now - last_state >= period:
                last_state = now
                with ctl.lock:
                    msg = state_message(engine, backend.name, {"rejected": bus.snapshot().get("rejected", 0)})
                bus.publish(keys.MOTION_STATE, msg)
            if stop.is_set() and outq.empty():
                break
    finally:
        stop.set()
        if presence is not None:
            presence.close()
        for t in threads:
            t.join(timeout=5.0)
        # whatever the loop produced while stopping
        while not outq.empty():
            publish(outq.get_nowait())
