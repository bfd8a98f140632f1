"""Which services a process can reach right now, from their liveliness tokens.

A service announces itself with a token (``Bus.announce``); the token disappears
when the service stops, crashes, or when the link to its host goes down for longer
than the session lease (``lease_ms`` of the host files). So a process on the robot
host can tell, within about one lease, that the GPU PC's services are out of reach,
and, for example, send the robot to its safe pose until they are back::

    presence = Presence(bus, ("gsd", "sgen"), on_change=lambda svc, up: ...)
    presence.start()
    presence.missing()   # ["sgen"] while sgen is unreachable

Tokens of services for every robot (announced under ``all``) count for each robot.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

import zenoh

from common import keys

if TYPE_CHECKING:
    from common.bus import Bus

log = logging.getLogger(__name__)


class Presence:
    """Tracks the live instances of ``services`` for ``robot`` (default: the bus's)."""

    def __init__(
        self,
        bus,
        services: Iterable[str],
        robot: str | None = None,
        on_change: Callable[[str, bool], None] | None = None,
    ):
        self.bus = bus
        self.services = tuple(services)
        self.robot = robot or bus.robot
        self.on_change = on_change
        self._instances: dict[str, set[str]] = {s: set() for s in self.services}
        self._cv = threading.Condition()
        self._subs: list = []
        self.changed_at: dict[str, float] = {}

    def start(self) -> Presence:
        for robot in {self.robot, "all"}:
            key = keys.alive_pattern(robot)
            self._subs.append(self.bus.session.liveliness().declare_subscriber(key, self._on_token, history=True))
        return self

    def close(self) -> None:
        for s in self._subs:
            try:
                s.undeclare()
            except Exception:
                pass
        self._subs.clear()

    def _on_token(self, sample: zenoh.Sample) -> None:
        parsed = keys.parse_alive(str(sample.key_expr))
        if parsed is None or parsed[1] not in self._instances:
            return
        _robot, svc, inst = parsed
        gone = sample.kind == zenoh.SampleKind.DELETE
        with self._cv:
            was = bool(self._instances[svc])
            (self._instances[svc].discard if gone else self._instances[svc].add)(inst)
            now_up = bool(self._instances[svc])
            if was != now_up:
                self.changed_at[svc] = time.monotonic()
            self._cv.notify_all()
        if was != now_up:
            log.log(logging.INFO if now_up else logging.WARNING, "%s %s", svc, "reachable" if now_up else "lost")
            if self.on_change is not None:
                self.on_change(svc, now_up)

    def alive(self, service: str) -> bool:
        with self._cv:
            return bool(self._instances[service])

    def missing(self) -> list[str]:
        with self._cv:
            return [s for s in self.services if not self._instances[s]]

    def wait(self, pred: Callable[[Presence], bool], timeout: float) -> bool:
        with self._cv:
            return self._cv.wait_for(lambda: pred(self), timeout)


def alive_services(bus: Bus, timeout: float = 1.5, robot: str = keys.ANY_ROBOT) -> dict[str, dict[str, list[str]]]:
    """{robot: {service: [instance, ...]}} from the liveliness tokens on the bus."""
    out: dict[str, dict[str, list[str]]] = {}
    for reply in bus.session.liveliness().get(keys.alive_pattern(robot), timeout=timeout):
        if reply.ok is None:
            continue
        parsed = keys.parse_alive(str(reply.ok.key_expr))
        if parsed:
            r, svc, inst = parsed
            out.setdefault(r, {}).setdefault(svc, []).append(inst)
    for services in out.values():
        for insts in services.values():
            insts.sort()
    return out
