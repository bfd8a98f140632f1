"""Runs the Engine against a backend: the 50 Hz control loop, the watchdog, and
reconnection. Bus-free: the node gives it a ``sink`` for what to publish.

Threads: ``loop`` ticks the engine on an absolute schedule and is the only thread
that talks to the backend (every backend call that may hang has its own deadline);
``watchdog`` notices a loop that stopped ticking during motion and faults the
engine, so nothing more is queued onto a dead backend; once the loop has ticked on
time again for ``watchdog_s``, it reads where the robot is and goes to the safe pose
from there, and gestures are taken again (a stall of the machine, not of the robot,
must not end gesturing for the rest of the consultation). Inputs from the bus go
through ``on_label`` / ``on_trajectory`` / ``on_command`` under one lock.
"""

from __future__ import annotations

import logging
import os
import threading
import time
from collections import deque
from collections.abc import Callable

import numpy as np

from common.messages import Label, MotionCommand, Trajectory, Utterance
from services.motion.backends.base import Backend, BackendError, call_with_deadline
from services.motion.engine import Engine, TickOut
from services.motion.speech import SpeechSync

log = logging.getLogger(__name__)


class Controller:
    def __init__(
        self,
        engine: Engine,
        backend: Backend,
        sink: Callable[[TickOut], None],
        connect_timeout_s: float = 3.0,
        watchdog_s: float = 0.3,
        reconnect_s: float = 2.0,
        clock: Callable[[], float] = time.monotonic,
        rt_priority: int = 0,
        speech: SpeechSync | None = None,
    ):
        self.engine, self.backend, self.sink = engine, backend, sink
        self.speech = speech  #: the robot says each sentence as its gesture starts (None: silent)
        engine.connected = False  # set on the first successful connect
        self.dt = engine.cfg.dt
        self.connect_timeout_s, self.watchdog_s, self.reconnect_s = connect_timeout_s, watchdog_s, reconnect_s
        self.clock = clock
        self.rt_priority = rt_priority
        self.lock = threading.Lock()
        self.tick_starts: deque[float] = deque(maxlen=20000)
        self.last_tick_done = clock()
        self.sends = 0
        self._next_connect = 0.0
        self._connect_worker: threading.Thread | None = None
        self._connect_box: dict = {}
        self._connect_t0 = 0.0
        self._connect_late = False
        self._wake = threading.Event()
        self._stall: str | None = None  # the watchdog's fault, while the loop is not yet back on time
        self._on_time = 0  # ticks on time since that fault

    # -- inputs (bus threads) -----------------------------------------------------
    def on_utterance(self, msg: Utterance, age_s: float = 0.0) -> None:
        # age_s > 0: history past its window (common.bus), which ends stale; nothing to say or fit
        if self.speech is not None and not age_s:
            self.speech.on_utterance(msg.utterance_id, msg.text, msg.audio, msg.sample_rate)
        with self.lock:
            self.engine.on_utterance(msg.utterance_id, self.clock(), age_s)

    def on_label(self, msg: Label, age_s: float = 0.0) -> None:
        with self.lock:
            self.engine.on_label(msg, self.clock(), age_s)

    def on_trajectory(self, msg: Trajectory, age_s: float = 0.0) -> str | None:
        if self.speech is not None and not age_s:
            msg = self.speech.fit(msg)  # lasts as long as its speech (the safety stage still limits it)
        with self.lock:
            return self.engine.on_trajectory(msg, self.clock(), age_s)

    def on_upstream(self, missing: list[str]) -> None:
        with self.lock:
            self.engine.on_upstream(missing, self.clock())

    def on_command(self, msg: MotionCommand) -> None:
        with self.lock:
            self.engine.on_command(msg.command, self.clock(), msg.reason)
        if msg.command == "estop":
            self._wake.set()

    # -- backend --------------------------------------------------------------------
    def _try_connect(self, now: float) -> None:
        """Non-blocking: at most one connect worker at a time, polled every tick.

        A connect that hangs (qi against a host that never answers) stays in its
        daemon worker; after ``connect_timeout_s`` the engine is faulted, the loop
        keeps ticking, and no second worker is started until the first returns."""
        w = self._connect_worker
        if w is None:
            if now < self._next_connect:
                return
            box: dict = {}
            w = threading.Thread(target=self._connect_work, args=(box,), name="motion-connect", daemon=True)
            self._connect_worker, self._connect_box, self._connect_t0 = w, box, now
            w.start()
            w.join(min(self.connect_timeout_s, self.dt / 2))  # a fast connect is seen on this tick
        if w.is_alive():
            if now - self._connect_t0 > self.connect_timeout_s and not self._connect_late:
                self._connect_late = True
                with self.lock:
                    self.engine.on_backend_fault(
                        f"{self.backend.name} connect did not answer within {self.connect_timeout_s:g} s", now
                    )
            return
        box, self._connect_worker, self._connect_late = self._connect_box, None, False
        self._next_connect = now + self.reconnect_s
        if "error" in box:
            with self.lock:
                self.engine.on_backend_fault(f"{self.backend.name} connect failed: {box['error']}", self.clock())
            log.warning("backend %s: %s (retry in %g s)", self.backend.name, box["error"], self.reconnect_s)
            return
        log.info("backend %s connected", self.backend.name)
        with self.lock:
            self.engine.set_measured(box.get("measured"))
            if self.engine.fault is not None:
                self.engine.on_backend_ok(box.get("measured"), self.clock())

    def _connect_work(self, box: dict) -> None:
        try:
            self.backend.connect()
            box["measured"] = self.backend.read()
        except Exception as exc:
            box["error"] = exc

    def _apply(self, out: TickOut) -> None:
        try:
            if out.stiffness is not None and self.backend.supports_stiffness:
                self.backend.set_stiffness(out.stiffness)
            if out.command is not None:
                self.backend.send(out.command)
                self.sends += 1
        except BackendError as exc:
            with self.lock:
                self.engine.on_backend_fault(str(exc), self.clock())
            self._next_connect = self.clock() + self.reconnect_s
            try:  # stop whatever the robot still does, under its own deadline
                call_with_deadline(self.backend.halt, timeout=0.2, what="halt")
                self.backend.disconnect()
            except BackendError:
                pass

    # -- loops ------------------------------------------------------------------------
    def _realtime(self) -> None:
        """SCHED_FIFO for this thread only (Linux; needs CAP_SYS_NICE), when asked."""
        if self.rt_priority <= 0:
            return
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(self.rt_priority))
            log.info("control loop at SCHED_FIFO priority %d", self.rt_priority)
        except (AttributeError, OSError) as exc:
            log.warning("cannot raise the control loop's priority: %s", exc)

    def loop(self, stop: threading.Event) -> None:
        self._realtime()
        next_t = self.clock()
        try:
            while not stop.is_set():
                now = self.clock()
                self.tick_starts.append(now)
                if self._connect_worker is not None or not self.backend.is_connected:
                    self._try_connect(now)
                with self.lock:
                    out = self.engine.tick(self.clock())
                    estop = self.engine.estop
                    if self.speech is not None:
                        self.speech.on_tick(self.engine.current, self.clock(), self.dt)
                if estop:
                    self._halt_once()
                else:
                    self._halted = False
                if self._connect_worker is None and self.backend.is_connected:
                    self._apply(out)
                self.last_tick_done = self.clock()
                if self._stall is not None:
                    self._recover_from_stall(now)
                if out.changed or out.outcomes or out.sent:
                    self.sink(out)
                next_t += self.dt
                delay = next_t - self.clock()
                if delay < -self.dt:  # fell behind: resynchronise instead of bursting
                    next_t = self.clock()
                    delay = 0.0
                if delay > 0 and self._wake.wait(delay):
                    self._wake.clear()
                    next_t = self.clock()
        finally:
            with self.lock:
                self.engine.shutdown(self.clock())
                out = self.engine.tick(self.clock())
            self.sink(out)
            try:
                self.backend.disconnect()
            except BackendError:
                pass

    _halted = False

    def _halt_once(self) -> None:
        if not self._halted and self.backend.is_connected:
            self._halted = True
            try:
                call_with_deadline(self.backend.halt, timeout=0.2, what="halt")
            except BackendError as exc:
                log.error("halt failed: %s", exc)
            if self.speech is not None:
                self.speech.stop()

    def watchdog(self, stop: threading.Event) -> None:
        while not stop.wait(self.watchdog_s / 4):
            now = self.clock()
            with self.lock:
                moving = self.engine.current is not None or self.engine.fading is not None
                if moving and now - self.last_tick_done > self.watchdog_s and self.engine.fault is None:
                    reason = f"control loop silent for {now - self.last_tick_done:.2f} s"
                    self.engine.on_backend_fault(reason, now)
                    self._stall, self._on_time = reason, 0

    def _recover_from_stall(self, tick_start: float) -> None:
        """Called after each tick while the watchdog's fault stands: after ``watchdog_s``
        of ticks on time, read the robot's pose (under a deadline) and let the engine go to
        the safe pose from it. A failed read is a backend fault like any other: disconnect,
        and the reconnect clears it."""
        gap = self.tick_starts[-1] - self.tick_starts[-2] if len(self.tick_starts) > 1 else 0.0
        on_time = self.last_tick_done - tick_start < self.dt and gap < 2 * self.dt
        self._on_time = self._on_time + 1 if on_time else 0
        if self._on_time * self.dt < self.watchdog_s:
            return
        reason, self._stall = self._stall, None
        if self.engine.fault != reason or self._connect_worker is not None or not self.backend.is_connected:
            return  # another fault, or a reconnect under way, owns the recovery
        try:
            measured = call_with_deadline(self.backend.read, timeout=0.2, what="read")
        except BackendError as exc:
            with self.lock:
                self.engine.on_backend_fault(str(exc), self.clock())
            self._next_connect = self.clock() + self.reconnect_s
            try:
                self.backend.disconnect()
            except BackendError:
                pass
            return
        log.warning("control loop on time again after %s: to the safe pose", reason)
        with self.lock:
            if self.engine.fault == reason:
                self.engine.on_backend_ok(measured, self.clock())

    def start(self, stop: threading.Event) -> list[threading.Thread]:
        threads = [
            threading.Thread(target=self.loop, args=(stop,), name="motion-control", daemon=True),
            threading.Thread(target=self.watchdog, args=(stop,), name="motion-watchdog", daemon=True),
        ]
        for t in threads:
            t.start()
        return threads

    def jitter_ms(self) -> np.ndarray:
        """|actual - nominal| tick period, ms, over the recorded ticks."""
        t = np.array(self.tick_starts)
        return np.abs(np.diff(t) - self.dt) * 1000.0 if len(t) > 1 else np.zeros(0)
