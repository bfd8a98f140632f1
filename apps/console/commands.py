"""Operator commands the console sent, and whether the arbiter's state confirmed them.

A command is *confirmed* when a MotionState shows its effect (estop: e-stopped;
release: not e-stopped; activate: active; deactivate: inactive), and *refused* when
no state shows it within ``timeout_s`` -- with the likely reason (an activate while
e-stopped, no arbiter alive, no arbiter listening) -- or when it could not be sent.
Pure: no bus, no clock of its own.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

COMMANDS = ("activate", "deactivate", "estop", "release")
Status = Literal["pending", "confirmed", "refused"]


@dataclass(frozen=True)
class ArbiterFlags:
    """The two flags of a MotionState a command is judged by."""

    active: bool
    estop: bool


EFFECT: dict[str, Callable[[ArbiterFlags], bool]] = {
    "estop": lambda a: a.estop,
    "release": lambda a: not a.estop,
    "activate": lambda a: a.active and not a.estop,
    "deactivate": lambda a: not a.active,
}
WORDS = {"estop": "e-stopped", "release": "released", "activate": "active", "deactivate": "inactive"}


@dataclass
class CommandRecord:
    id: int
    command: str
    reason: str
    sent_at: float
    client_id: str = ""
    status: Status = "pending"
    detail: str = ""
    done_at: float | None = None

    def as_json(self) -> dict[str, object]:
        return {
            "id": self.id,
            "client_id": self.client_id,
            "command": self.command,
            "reason": self.reason,
            "sent_at": self.sent_at,
            "status": self.status,
            "detail": self.detail,
            "confirm_ms": None if self.done_at is None else round((self.done_at - self.sent_at) * 1000, 1),
        }


@dataclass
class CommandTracker:
    """The commands of one robot: pending ones, and the last ten that ended."""

    timeout_s: float = 2.0
    pending: list[CommandRecord] = field(default_factory=list)
    ended: deque[CommandRecord] = field(default_factory=lambda: deque(maxlen=10))
    _next: int = 1

    def sent(
        self, command: str, reason: str, at: float, flags: ArbiterFlags | None, client_id: str = ""
    ) -> CommandRecord:
        if command not in EFFECT:
            raise ValueError(f"unknown command {command!r}; accepted: {', '.join(COMMANDS)}")
        rec = CommandRecord(self._next, command, reason, at, client_id)
        self._next += 1
        if flags is not None and EFFECT[command](flags):
            self._end(rec, "confirmed", f"already {WORDS[command]}", at)
        else:
            self.pending.append(rec)
        return rec

    def undelivered(self, rec: CommandRecord, why: str, at: float) -> None:
        if rec in self.pending:
            self.pending.remove(rec)
            self._end(rec, "refused", why, at)

    def on_state(self, flags: ArbiterFlags, at: float) -> bool:
        """A MotionState arrived; True when it ended a pending command."""
        done = [r for r in self.pending if EFFECT[r.command](flags)]
        for r in done:
            self.pending.remove(r)
            self._end(r, "confirmed", f"arbiter reports {WORDS[r.command]}", at)
        return bool(done)

    def expire(self, at: float, flags: ArbiterFlags | None, arbiter_alive: bool) -> bool:
        """Refuse what is overdue; True when something ended."""
        late = [r for r in self.pending if at - r.sent_at >= self.timeout_s]
        for r in late:
            self.pending.remove(r)
            self._end(r, "refused", refusal(r.command, flags, arbiter_alive, self.timeout_s), at)
        return bool(late)

    def _end(self, rec: CommandRecord, status: Status, detail: str, at: float) -> None:
        rec.status, rec.detail, rec.done_at = status, detail, at
        self.ended.append(rec)

    def as_json(self) -> list[dict[str, object]]:
        return [r.as_json() for r in (*self.ended, *self.pending)]


def refusal(command: str, flags: ArbiterFlags | None, arbiter_alive: bool, timeout_s: float) -> str:
    """Why a command was not confirmed, as the operator should read it."""
    if not arbiter_alive:
        return "no motion arbiter is alive for this robot"
    if command == "activate" and flags is not None and flags.estop:
        return "the arbiter is e-stopped (release first, then activate)"
    return f"motion/state did not show it within {timeout_s:g} s"
