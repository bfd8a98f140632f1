"""What the console shows, built from decoded bus messages: the pure core.

``ConsoleState`` holds one ``RobotView`` per followed robot and is fed by the bus
adapter (apps/console/live.py) or a recording (apps/console/replay.py) through
``on_message`` and ``on_alive``; the web server asks it for ``delta(since)``, the
parts that changed after a revision, so a page that falls behind gets the latest
state, never a queue. Every change bumps one revision counter; listeners
(``add_listener``) are told after each change, outside the lock.
"""

from __future__ import annotations

import logging
import threading
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from apps.console.commands import ArbiterFlags, CommandRecord, CommandTracker
from apps.console.figure import figure
from common.joints import REST_POSE, SAFE_POSE
from common.messages import (
    CameraFrame,
    Label,
    Message,
    MotionCommand,
    MotionState,
    Outcome,
    ServiceState,
    SpeechAct,
    Utterance,
)

log = logging.getLogger(__name__)
#: a pose within this many radians of the safe (rest) pose on every joint is "at" it
POSE_TOL = 0.05
GESTURE_PATH = {SpeechAct.CONSENT: "mimic", SpeechAct.INSTRUCTION: "mimic"}
ALL_ROBOTS = "all"  #: services announced for every robot (common.presence)


@dataclass
class Row:
    """One utterance as the page lists it."""

    id: str
    rev: int
    seq: int | None = None
    text: str = ""
    heard_at: float | None = None
    label: str | None = None
    confidence: float | None = None
    backend: str = ""
    gsd_ms: float | None = None
    path: str | None = None
    status: str = "heard"
    reason: str = ""
    latency_ms: float | None = None

    def as_json(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if k != "rev"}


@dataclass
class RobotView:
    robot: str
    max_rows: int
    rev: dict[str, int] = field(default_factory=dict)
    instances: dict[str, set[str]] = field(default_factory=dict)
    lost: dict[str, float] = field(default_factory=dict)  #: service -> when its last instance went
    service_info: dict[str, dict[str, Any]] = field(default_factory=dict)
    rows: OrderedDict[str, Row] = field(default_factory=OrderedDict)
    arbiter: dict[str, Any] = field(default_factory=dict)
    flags: ArbiterFlags | None = None
    pose: np.ndarray | None = None
    camera: dict[str, Any] | None = None  #: the newest encoded frame's seq, t, at, width
    jpeg: bytes | None = None  #: ...and its JPEG, which travels on its own (``frames``)
    frame: CameraFrame | None = None  #: the newest frame not yet encoded
    last_command: dict[str, Any] | None = None
    state_sent_at: float = 0.0  #: when an unchanged MotionState last made an update
    commands: CommandTracker = field(default_factory=CommandTracker)

    def alive(self, service: str) -> bool:
        return bool(self.instances.get(service))

    def services_json(self) -> dict[str, Any]:
        names = sorted(set(self.instances) | set(self.service_info) | set(self.lost))
        return {
            s: {
                "alive": self.alive(s),
                "instances": len(self.instances.get(s, ())),
                "lost_at": None if self.alive(s) else self.lost.get(s),
                **self.service_info.get(s, {}),
            }
            for s in names
        }


def _near(pose: np.ndarray, target: np.ndarray) -> bool:
    return bool(np.max(np.abs(pose - target)) <= POSE_TOL)


class ConsoleState:
    """Thread-safe: the bus's callback threads write, the server's loop reads."""

    def __init__(self, robots: list[str], max_rows: int = 200, command_timeout_s: float = 2.0):
        if not robots:
            raise ValueError("follow at least one robot")
        self._lock = threading.RLock()
        self._rev = 0
        self.robots = {r: RobotView(r, max_rows) for r in robots}
        for v in self.robots.values():
            v.commands.timeout_s = command_timeout_s
        self.security: dict[str, int] = {"rejected_logins": 0, "malformed_messages": 0, "refused_commands": 0}
        self.security_rev = 0
        self.notices: list[dict[str, Any]] = []  #: the last errors worth showing every page
        self._listeners: list[Callable[[], None]] = []

    # -- plumbing ------------------------------------------------------------
    def add_listener(self, fn: Callable[[], None]) -> None:
        self._listeners.append(fn)

    def remove_listener(self, fn: Callable[[], None]) -> None:
        if fn in self._listeners:
            self._listeners.remove(fn)

    def _notify(self) -> None:
        for fn in list(self._listeners):
            fn()

    def _bump(self, view: RobotView, section: str) -> int:
        self._rev += 1
        view.rev[section] = self._rev
        return self._rev

    @property
    def rev(self) -> int:
        with self._lock:
            return self._rev

    def reset(self) -> None:
        """Forget everything seen (a replay seeking backwards)."""
        with self._lock:
            for r, v in list(self.robots.items()):
                fresh = RobotView(r, v.max_rows)
                fresh.commands.timeout_s = v.commands.timeout_s
                self.robots[r] = fresh
                for section in ("services", "utterances", "arbiter", "figure", "camera", "commands"):
                    self._bump(fresh, section)
        self._notify()

    def touch(self) -> None:
        """Something outside the state moved (a replay's timeline): wake the pages."""
        with self._lock:
            self._rev += 1
        self._notify()

    # -- inputs --------------------------------------------------------------
    def on_alive(self, robot: str, service: str, instance: str, up: bool, at: float) -> None:
        changed = False
        with self._lock:
            for v in self._views(robot):
                insts = v.instances.setdefault(service, set())
                if (instance in insts) == up:
                    continue
                was = bool(insts)
                (insts.add if up else insts.discard)(instance)
                if was and not insts:
                    v.lost[service] = at
                elif insts:
                    v.lost.pop(service, None)
                self._bump(v, "services")
                changed = True
        if changed:
            self._notify()

    def on_message(self, msg: Message, at: float) -> None:
        """One decoded message; ``at`` is when the console got it (Unix seconds)."""
        with self._lock:
            views = self._views(msg.robot)
            for v in views:
                self._apply(v, msg, at)
        if views:
            self._notify()

    def _views(self, robot: str) -> list[RobotView]:
        if robot == ALL_ROBOTS:
            return list(self.robots.values())
        v = self.robots.get(robot)
        return [v] if v is not None else []

    def _apply(self, v: RobotView, msg: Message, at: float) -> None:
        if isinstance(msg, Utterance):
            row = self._row(v, msg.utterance_id)
            row.seq, row.text, row.heard_at = msg.seq, msg.text, msg.stamp
        elif isinstance(msg, Label):
            row = self._row(v, msg.utterance_id)
            row.label, row.confidence, row.backend, row.gsd_ms = (
                msg.label.value,
                round(msg.confidence, 3),
                msg.backend,
                round(msg.latency_ms, 1),
            )
            row.text = row.text or msg.text
            if row.heard_at is None and msg.utterance_stamp:
                row.heard_at = msg.utterance_stamp
            if row.path is None:
                row.path = GESTURE_PATH.get(msg.label, "sgen")
            if row.status == "heard":
                row.status = "labelled"
            if msg.reason:
                row.reason = msg.reason
        elif isinstance(msg, Outcome):
            self._on_outcome(v, msg)
        elif isinstance(msg, MotionState):
            self._on_state(v, msg, at)
        elif isinstance(msg, MotionCommand):
            v.last_command = {"command": msg.command, "reason": msg.reason, "at": msg.stamp}
            self._bump(v, "arbiter")
        elif isinstance(msg, ServiceState):
            v.service_info[msg.service] = {
                "rejected": int(msg.counters.get("rejected", 0)),
                "last_reject": msg.last_reject,
                "state_at": at,
            }
            self._bump(v, "services")
            if msg.service == "motion":
                fault = str(msg.info.get("fault", "") or "")
                faults = int(msg.info.get("backend_faults", 0) or 0)
                if v.arbiter.get("fault") != fault or v.arbiter.get("backend_faults") != faults:
                    v.arbiter.update(fault=fault, backend_faults=faults)
                    self._bump(v, "arbiter")
        elif isinstance(msg, CameraFrame):
            v.frame = msg

    def _row(self, v: RobotView, uid: str) -> Row:
        row = v.rows.get(uid)
        if row is None:
            row = Row(uid, 0)
            v.rows[uid] = row
            while len(v.rows) > v.max_rows:
                v.rows.popitem(last=False)
        row.rev = self._bump(v, "utterances")
        return row

    def _on_outcome(self, v: RobotView, o: Outcome) -> None:
        row = self._row(v, o.utterance_id)
        row.status, row.reason = o.status, o.reason
        if o.source is not None:
            row.path = o.source
        if o.label is not None and row.label is None:
            row.label = o.label.value
        row.latency_ms = None if o.latency_ms is None else round(o.latency_ms, 1)

    def _on_state(self, v: RobotView, s: MotionState, at: float) -> None:
        flags = ArbiterFlags(active=s.active, estop=s.estop)
        pose = np.asarray(s.pose, dtype=float)
        arbiter = {
            "mode": "e-stopped" if s.estop else "active" if s.active else "inactive",
            "active": s.active,
            "estop": s.estop,
            "backend": s.backend,
            "executing": s.executing,
            "queued": list(s.queued),
            "at_safe_pose": _near(pose, SAFE_POSE),
            "at_rest": _near(pose, REST_POSE),
            "upstream_lost": int(s.counters.get("upstream_lost", 0)),
            "stale": int(s.counters.get("stale", 0)),
            "rejected": int(s.counters.get("rejected", 0)),
            "executed": int(s.counters.get("executed", 0)),
            "dropped": int(s.counters.get("dropped", 0)),
            "state_at": at,
        }
        keep: dict[str, Any] = {k: v.arbiter[k] for k in ("fault", "backend_faults") if k in v.arbiter}
        changed = {k: x for k, x in arbiter.items() if k != "state_at"} != {
            k: x for k, x in v.arbiter.items() if k not in ("state_at", "fault", "backend_faults")
        }
        v.arbiter = {**arbiter, **keep}
        # the state's time ticks every message; the page needs it only when something else moved
        # or once a second, so an idle arbiter costs one small update a second
        if changed or at - v.state_sent_at >= 1.0:
            v.state_sent_at = at
            self._bump(v, "arbiter")
        v.flags = flags
        if v.pose is None or not np.array_equal(pose, v.pose):
            v.pose = pose
            self._bump(v, "figure")
        if v.commands.on_state(flags, at):
            self._bump(v, "commands")

    # -- commands --------------------------------------------------------------
    def command_sent(self, robot: str, command: str, reason: str, at: float, client_id: str = "") -> CommandRecord:
        with self._lock:
            v = self.robots[robot]
            rec = v.commands.sent(command, reason, at, v.flags, client_id)
            self._bump(v, "commands")
        self._notify()
        return rec

    def command_undelivered(self, robot: str, rec: CommandRecord, why: str, at: float) -> None:
        with self._lock:
            v = self.robots[robot]
            v.commands.undelivered(rec, why, at)
            self.security["refused_commands"] += 1
            self.security_rev = self._bump(v, "commands")
        log.warning("%s for %s refused: %s", rec.command, robot, why)
        self._notify()

    def tick(self, at: float) -> None:
        """Refuse overdue commands (called a few times a second)."""
        refused: list[tuple[str, CommandRecord]] = []
        with self._lock:
            for v in self.robots.values():
                before = set(map(id, v.commands.pending))
                if v.commands.expire(at, v.flags, v.alive("motion")):
                    gone = [r for r in v.commands.ended if id(r) in before]
                    self.security["refused_commands"] += len(gone)
                    self.security_rev = self._bump(v, "commands")
                    refused += [(v.robot, r) for r in gone]
        for robot, r in refused:
            log.warning("%s for %s refused: %s", r.command, robot, r.detail)
        if refused:
            self._notify()

    def count(self, what: str, message: str) -> None:
        """A rejected login or a malformed page message: counted, and shown on every page."""
        with self._lock:
            self.security[what] = self.security.get(what, 0) + 1
            self.notices = [*self.notices[-9:], {"what": what, "message": message}]
            self._rev += 1
            self.security_rev = self._rev
        self._notify()

    # -- camera ----------------------------------------------------------------
    def encode_frames(self, encode: Callable[[np.ndarray], bytes], at: float) -> bool:
        """JPEG-encode the newest frame of each robot (others were dropped); True if any."""
        with self._lock:
            todo = [(v, v.frame) for v in self.robots.values() if v.frame is not None]
            for v, _ in todo:
                v.frame = None
        done = []
        for v, f in todo:
            assert f is not None
            done.append((v, f, encode(f.image)))
        with self._lock:
            for v, f, jpeg in done:
                v.camera = {"seq": f.seq, "t": f.t, "at": at, "width": int(f.image.shape[1])}
                v.jpeg = jpeg
                self._bump(v, "camera")
        if done:
            self._notify()
        return bool(done)

    # -- output ----------------------------------------------------------------
    def frames(self, since: int) -> tuple[int, list[tuple[str, dict[str, Any], bytes]]]:
        """(revision, [(robot, frame meta, JPEG)] of the frames encoded after ``since``)."""
        with self._lock:
            out = [
                (r, dict(v.camera), v.jpeg)
                for r, v in self.robots.items()
                if v.jpeg is not None and v.camera is not None and (v.rev.get("camera", 0) > since or since == 0)
            ]
            return self._rev, out

    def delta(self, since: int) -> tuple[int, dict[str, Any]]:
        """(revision, the parts of every robot changed after ``since``; since=0: everything).
        Camera frames are not in it: they go on their own (``frames``)."""
        with self._lock:
            out: dict[str, Any] = {}
            for r, v in self.robots.items():
                part: dict[str, Any] = {}
                if v.rev.get("services", 0) > since or since == 0:
                    part["services"] = v.services_json()
                if v.rev.get("utterances", 0) > since or since == 0:
                    part["utterances"] = [row.as_json() for row in v.rows.values() if row.rev > since]
                    part["utterance_ids"] = list(v.rows)
                if v.rev.get("arbiter", 0) > since or since == 0:
                    part["arbiter"] = {**v.arbiter, "last_command": v.last_command}
                if (v.rev.get("figure", 0) > since or since == 0) and v.pose is not None:
                    part["figure"] = {"pose": [round(float(x), 4) for x in v.pose], **figure(v.pose)}
                if v.rev.get("commands", 0) > since or since == 0:
                    part["commands"] = v.commands.as_json()
                if part:
                    out[r] = part
            delta: dict[str, Any] = {"robots": out}
            if self.security_rev > since or since == 0:
                delta["security"] = dict(self.security)
                delta["notices"] = list(self.notices)
            return self._rev, delta
