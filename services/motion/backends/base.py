"""The backend interface and the deadline runner every robot call goes through."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")


class BackendError(RuntimeError):
    """The backend cannot do what was asked (not connected, refused, failed)."""


class BackendTimeout(BackendError):
    """A backend call did not answer within its deadline."""


def call_with_deadline(fn: Callable[..., T], *args: Any, timeout: float, what: str = "call") -> T:
    """Run ``fn(*args)`` in a daemon worker; raise BackendTimeout after ``timeout`` s.

    A call that hangs (a qi connect to a host that never answers cannot be
    cancelled) is left behind in its daemon thread; the caller goes on."""
    box: dict[str, Any] = {}
    done = threading.Event()

    def work() -> None:
        try:
            box["value"] = fn(*args)
        except BaseException as exc:
            box["error"] = exc
        finally:
            done.set()

    threading.Thread(target=work, name=f"deadline-{what}", daemon=True).start()
    if not done.wait(timeout):
        raise BackendTimeout(f"{what} did not answer within {timeout:g} s")
    if "error" in box:
        err = box["error"]
        if isinstance(err, BackendError):
            raise err
        raise BackendError(f"{what} failed: {err}") from err
    return box["value"]


class Backend:
    """connect() / is_connected / send(positions) -> sent / disconnect(), with ``with``.

    ``send`` takes 12 angles (common.joints order, already safe) and returns what
    it actually commanded. ``set_stiffness`` is a no-op where unsupported;
    ``read`` returns measured angles or None."""

    name = "base"
    supports_stiffness = False

    def connect(self) -> None:
        raise NotImplementedError

    @property
    def is_connected(self) -> bool:
        raise NotImplementedError

    def send(self, positions: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def disconnect(self) -> None:
        raise NotImplementedError

    def set_stiffness(self, on: bool) -> None:
        return None

    def read(self) -> np.ndarray | None:
        return None

    def halt(self) -> None:
        return None

    def __enter__(self) -> Backend:
        self.connect()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.disconnect()
