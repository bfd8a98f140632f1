"""Who may open the console: a token checked in constant time, a session cookie made
from it, and a lock-out for an address that keeps guessing. Pure, clock injected."""

from __future__ import annotations

import hashlib
import hmac
import secrets
import time
from collections.abc import Callable

COOKIE = "medgest_console"
MAX_FAILURES = 5  #: wrong tokens from one address within WINDOW_S before it is locked out
WINDOW_S = 60.0
LOCKOUT_S = 60.0


def new_token() -> str:
    return secrets.token_urlsafe(24)


class Auth:
    """``token`` empty: everyone who reaches the listen address may use the page."""

    def __init__(self, token: str = "", clock: Callable[[], float] = time.monotonic):
        self.token = token
        self.clock = clock
        self._session = hmac.new(token.encode(), b"medgest-console-session", hashlib.sha256).hexdigest()
        self._failures: dict[str, list[float]] = {}

    @property
    def required(self) -> bool:
        return bool(self.token)

    def session_value(self) -> str:
        return self._session

    def has_session(self, cookie: str | None) -> bool:
        return not self.required or (cookie is not None and hmac.compare_digest(cookie, self._session))

    def locked_out(self, client: str) -> bool:
        now = self.clock()
        recent = [t for t in self._failures.get(client, []) if now - t < WINDOW_S + LOCKOUT_S]
        self._failures[client] = recent
        return len(recent) >= MAX_FAILURES and now - recent[-1] < LOCKOUT_S

    def login(self, client: str, candidate: str) -> bool:
        """Whether ``candidate`` is the token; a wrong one counts against ``client``."""
        if not self.required:
            return True
        if self.locked_out(client):
            return False
        ok = hmac.compare_digest(candidate.encode(), self.token.encode())
        if not ok:
            self._failures.setdefault(client, []).append(self.clock())
        return ok
