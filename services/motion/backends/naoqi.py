"""NAOqi backend: the real Pepper through the ``qi`` package (ALMotion).

The SDK is described by the methods we call (``ALMotionLike``): production passes
the qi proxy, tests pass a fake. Every call runs under a deadline in a worker
thread (a qi connect to a host that accepts and never answers blocks for minutes
and cannot be cancelled), so a silent robot raises BackendTimeout instead of
hanging the control loop. Commands stream with ``setAngles`` once per control tick
(the arbiter has already limited them; ALMotion interpolates at 50 Hz);
``play`` sends a whole safe trajectory in one ``angleInterpolation``.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np

from common.joints import JOINT_NAMES, LOWER, N_JOINTS, UPPER
from services.motion.backends.base import Backend, BackendError, call_with_deadline

log = logging.getLogger(__name__)


class ALMotionLike(Protocol):
    def angleInterpolation(
        self, names: Sequence[str], angleLists: Sequence[Any], timeLists: Sequence[Any], isAbsolute: bool
    ) -> Any: ...

    def setAngles(self, names: Sequence[str], angles: Sequence[float], fractionMaxSpeed: float) -> Any: ...

    def setStiffnesses(self, names: Sequence[str], stiffnesses: Sequence[float]) -> Any: ...

    def getAngles(self, names: Sequence[str], useSensors: bool) -> Sequence[float]: ...


def qi_connect(url: str) -> Any:
    """Open a qi session to ``url`` and return it (the caller keeps it alive)."""
    import qi

    session = qi.Session()
    session.connect(url)
    return session


def qi_motion(url: str) -> tuple[ALMotionLike, Any]:
    session = qi_connect(url)
    return session.service("ALMotion"), session


class NaoqiBackend(Backend):
    name = "naoqi"
    supports_stiffness = True

    def __init__(
        self,
        url: str,
        call_timeout_s: float = 0.2,
        connect_timeout_s: float = 3.0,
        speed: float = 1.0,
        factory: Callable[[str], tuple[ALMotionLike, Any]] = qi_motion,
    ):
        self.url, self.call_timeout_s, self.connect_timeout_s, self.speed = (
            url,
            call_timeout_s,
            connect_timeout_s,
            speed,
        )
        self._factory = factory
        self._motion: ALMotionLike | None = None
        self._session: Any = None
        self._names = list(JOINT_NAMES)

    @classmethod
    def from_settings(cls, settings: Any) -> NaoqiBackend:
        return cls(settings.naoqi_url, settings.naoqi_call_timeout_s, settings.connect_timeout_s, settings.naoqi_speed)

    def connect(self) -> None:
        if self._motion is not None:
            return
        motion, session = call_with_deadline(
            self._factory, self.url, timeout=self.connect_timeout_s, what=f"NAOqi connect to {self.url}"
        )
        self._motion, self._session = motion, session
        log.info("connected to ALMotion at %s", self.url)

    @property
    def is_connected(self) -> bool:
        return self._motion is not None

    def _call(self, what: str, fn: Callable[..., Any], *args: Any, timeout: float | None = None) -> Any:
        if self._motion is None:
            raise BackendError("NAOqi backend is not connected")
        try:
            return call_with_deadline(fn, *args, timeout=timeout or self.call_timeout_s, what=f"ALMotion.{what}")
        except BackendError:
            self._motion = None  # a robot that does not answer must be reconnected
            raise

    def send(self, positions: np.ndarray) -> np.ndarray:
        q = np.clip(np.asarray(positions, dtype=float).reshape(N_JOINTS), LOWER, UPPER)
        m = self._need()
        self._call("setAngles", m.setAngles, self._names, [float(x) for x in q], float(self.speed))
        return q

    def set_stiffness(self, on: bool) -> None:
        m = self._need()
        self._call("setStiffnesses", m.setStiffnesses, self._names, [1.0 if on else 0.0] * N_JOINTS)

    def read(self) -> np.ndarray:
        m = self._need()
        a = np.asarray(self._call("getAngles", m.getAngles, self._names, True), dtype=float)
        if a.shape != (N_JOINTS,):
            raise BackendError(f"getAngles returned {a.shape}, expected ({N_JOINTS},)")
        return a

    def halt(self) -> None:
        """Freeze where the robot is: its measured angles become the target."""
        if self._motion is None:
            return
        here = self.read()
        m = self._need()
        self._call("setAngles", m.setAngles, self._names, [float(x) for x in here], float(self.speed))

    def play(self, times: np.ndarray, angles: np.ndarray) -> None:
        """Send a whole (already safe) trajectory in one blocking angleInterpolation."""
        t = np.asarray(times, dtype=float)
        a = np.clip(np.asarray(angles, dtype=float), LOWER, UPPER)
        if t[0] <= 0:  # ALMotion needs strictly positive times
            t = t - t[0] + 0.02
        m = self._need()
        self._call(
            "angleInterpolation",
            m.angleInterpolation,
            self._names,
            [a[:, j].tolist() for j in range(N_JOINTS)],
            [t.tolist()] * N_JOINTS,
            True,
            timeout=float(t[-1]) + 2.0,
        )

    def _need(self) -> ALMotionLike:
        if self._motion is None:
            raise BackendError("NAOqi backend is not connected")
        return self._motion

    def disconnect(self) -> None:
        session, self._motion, self._session = self._session, None, None
        if session is not None:
            try:
                call_with_deadline(session.close, timeout=1.0, what="qi session close")
            except BackendError as exc:
                log.warning("%s", exc)
