"""Safety planning off the control loop.

Planning a long trajectory (``services.motion.safety.make_safe`` on 6,000 frames) takes
tens of milliseconds: inside the 50 Hz ``tick()`` it would stop the command stream.
The engine hands each gesture's planning to a ``Planner`` when the gesture is queued and
only swaps in a plan that is ready; what depends on where the arm is when the gesture
starts (the blend into its first frame) is planned then, in well under a tick.

``Planner(threaded=True)`` plans on one worker thread, in order; ``threaded=False``
plans at once inside ``submit`` (deterministic, for tests and offline tools).
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from services.motion.safety import SafeTrajectory, SafetyError

log = logging.getLogger(__name__)


@dataclass
class Ticket:
    """One planning request: ``done`` is set once ``plan`` or ``error`` is."""

    fn: Callable[[], SafeTrajectory]
    plan: SafeTrajectory | None = None
    error: str = ""
    busy_s: float = 0.0  #: how long planning took
    cancelled: bool = False  #: the gesture left the queue: not planned if not yet begun
    done: threading.Event = field(default_factory=threading.Event)


class Planner:
    def __init__(self, threaded: bool = False, clock: Callable[[], float] = time.perf_counter):
        self.threaded = threaded
        self.clock = clock
        self.busy_max_s = 0.0  #: the longest single plan so far
        self.planned = 0
        self._inbox: queue.Queue[Ticket | None] = queue.Queue()
        self._thread: threading.Thread | None = None
        self._closed = False

    def submit(self, fn: Callable[[], SafeTrajectory]) -> Ticket:
        t = Ticket(fn)
        if not self.threaded or self._closed:
            self._run(t)
            return t
        if self._thread is None:
            self._thread = threading.Thread(target=self._work, name="motion-planner", daemon=True)
            self._thread.start()
        self._inbox.put(t)
        return t

    def close(self, timeout: float = 2.0) -> None:
        """Stop the worker (what it has not begun is cancelled) and wait for it."""
        self._closed = True
        if self._thread is not None:
            self._inbox.put(None)
            self._thread.join(timeout)

    def _work(self) -> None:
        while True:
            t = self._inbox.get()
            if t is None:
                return
            if t.cancelled or self._closed:
                t.error = "cancelled"
                t.done.set()
                continue
            self._run(t)

    def _run(self, t: Ticket) -> None:
        t0 = self.clock()
        try:
            t.plan = t.fn()
        except SafetyError as exc:
            t.error = str(exc)
        except Exception as exc:  # a bug must not kill the worker: the gesture is refused, logged
            log.exception("planning failed")
            t.error = f"planning failed: {type(exc).__name__}"
        t.busy_s = self.clock() - t0
        self.busy_max_s = max(self.busy_max_s, t.busy_s)
        self.planned += 1
        t.done.set()
