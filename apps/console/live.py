"""The console on the bus: a thin adapter between zenoh and the pure core.

Reads, per followed robot: asr/utterance, gsd/label, motion/outcome, motion/state,
motion/command (whoever sent it), camera/frame, the service states
(medgest/<robot>/state/*) and liveliness (medgest/<robot>/alive/**, and ``all``).
Writes: motion/command, a ``MotionCommand`` built from a validated page message --
exactly what ``medgest motion`` sends. Callbacks only decode and hand over: a slow
page never slows a zenoh thread, and JPEG encoding runs in the server's own thread;
camera frames beyond ``camera_fps`` per robot are dropped before they are decoded.
The console never sends anything by itself: closing it or its page moves nothing.
"""

from __future__ import annotations

import logging
import threading
import time

import zenoh

from apps.console.model import ALL_ROBOTS, ConsoleState
from common import keys
from common.bus import Bus
from common.codec import DecodeError, decode
from common.messages import (
    CameraFrame,
    Label,
    Message,
    MotionCommand,
    MotionState,
    Outcome,
    ServiceState,
    Utterance,
)

log = logging.getLogger(__name__)

STREAMS: tuple[tuple[str, type[Message]], ...] = (
    (keys.UTTERANCE, Utterance),
    (keys.LABEL, Label),
    (keys.MOTION_OUTCOME, Outcome),
    (keys.MOTION_STATE, MotionState),
    (keys.MOTION_COMMAND, MotionCommand),
    (keys.CAMERA, CameraFrame),
)


class FrameGate:
    """Lets one camera frame per robot through every ``1 / fps`` seconds; the others are
    dropped before they are decoded (a 640x480 frame is ~1 MB of msgpack)."""

    def __init__(self, fps: float, clock=time.monotonic):
        self.period = 1.0 / fps
        self.clock = clock
        self._last: dict[str, float] = {}
        self._lock = threading.Lock()

    def admit(self, robot: str) -> bool:
        now = self.clock()
        with self._lock:
            if now - self._last.get(robot, -self.period) < self.period:
                return False
            self._last[robot] = now
            return True


class LiveBus:
    """Feeds ``state`` from ``bus`` and sends operator commands; use ``start()`` then ``close()``."""

    def __init__(self, bus: Bus, state: ConsoleState, camera_fps: float = 5.0):
        self.bus = bus
        self.state = state
        self.frames = FrameGate(camera_fps)
        self._liveliness: list = []
        self._lock = threading.Lock()

    def start(self) -> LiveBus:
        for robot in self.state.robots:
            for stream, model in STREAMS:
                if stream != keys.CAMERA:
                    self.bus.subscribe(stream, model, self._handler(), robot=robot)
            self.bus.subscribe_raw(keys.key(robot, keys.CAMERA), self._on_frame(robot))
            self.bus.subscribe_raw(keys.state_key(robot, "*"), self._on_service_state)
        self.bus.subscribe_raw(keys.state_key(ALL_ROBOTS, "*"), self._on_service_state)
        for robot in {*self.state.robots, ALL_ROBOTS}:
            sub = self.bus.session.liveliness().declare_subscriber(
                keys.alive_pattern(robot), self._on_token, history=True
            )
            self._liveliness.append(sub)
        return self

    def close(self) -> None:
        for h in self._liveliness:
            try:
                h.undeclare()
            except Exception:
                pass
        self._liveliness.clear()

    def _handler(self):
        def on_msg(msg: Message) -> None:
            self.state.on_message(msg, time.time())

        return on_msg

    def _on_frame(self, robot: str):
        def on_sample(sample: zenoh.Sample) -> None:
            if not self.frames.admit(robot):
                return
            try:
                msg = decode(sample.payload.to_bytes(), CameraFrame)
            except DecodeError as exc:
                self.bus.reject(keys.CAMERA, str(exc))
                return
            if msg.robot != robot:
                self.bus.reject(keys.CAMERA, f"robot {msg.robot!r} in a frame on {sample.key_expr}")
                return
            self.state.on_message(msg, time.time())

        return on_sample

    def _on_service_state(self, sample: zenoh.Sample) -> None:
        try:
            msg = decode(sample.payload.to_bytes(), ServiceState)
        except DecodeError as exc:
            self.bus.reject(keys.SERVICE_STATE, str(exc))
            return
        self.state.on_message(msg, time.time())

    def _on_token(self, sample: zenoh.Sample) -> None:
        parsed = keys.parse_alive(str(sample.key_expr))
        if parsed is None:
            return
        robot, service, instance = parsed
        if service == self.bus.service and instance == self.bus.instance:
            return
        up = sample.kind != zenoh.SampleKind.DELETE
        if not up:
            log.warning("%s of %s is gone (liveliness)", service, robot)
        self.state.on_alive(robot, service, instance, up, time.time())

    def send(self, robot: str, command: str, reason: str) -> str | None:
        """Publish a MotionCommand; None once it is out, else why it is not. Whether the
        arbiter took it, motion/state tells (the core's command tracker)."""
        if robot not in self.state.robots:
            return f"robot {robot!r} is not followed by this console"
        msg = MotionCommand(robot=robot, command=command, reason=reason)
        try:
            with self._lock:
                self.bus.publish(keys.MOTION_COMMAND, msg)
        except zenoh.ZError as exc:
            log.error("cannot send %s to %s: %s", command, robot, exc)
            return f"not sent: {exc}"
        log.info("sent %s to %s (%s)", command, robot, reason)
        return None
