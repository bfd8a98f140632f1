"""Record backend: writes every command it would send to a JSON-lines file
(``{"t": unix time, "angles": [12]}`` per line, plus stiffness lines)."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import IO, Any

import numpy as np

from common.joints import JOINT_NAMES, N_JOINTS
from services.motion.backends.base import Backend, BackendError


class RecordBackend(Backend):
    name = "record"
    supports_stiffness = True

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._f: IO[str] | None = None
        self.count = 0

    @classmethod
    def from_settings(cls, settings: Any) -> RecordBackend:
        return cls(settings.record_path)

    def connect(self) -> None:
        if self._f is not None:
            return
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._f = self.path.open("a", buffering=1)
        except OSError as exc:
            raise BackendError(f"cannot open {self.path}: {exc}") from None
        self._f.write(json.dumps({"t": time.time(), "joint_names": list(JOINT_NAMES)}) + "\n")

    @property
    def is_connected(self) -> bool:
        return self._f is not None

    def send(self, positions: np.ndarray) -> np.ndarray:
        if self._f is None:
            raise BackendError("record backend is not connected")
        q = np.asarray(positions, dtype=float).reshape(N_JOINTS)
        self._f.write(json.dumps({"t": round(time.time(), 6), "angles": [round(float(a), 6) for a in q]}) + "\n")
        self.count += 1
        return q

    def set_stiffness(self, on: bool) -> None:
        if self._f is not None:
            self._f.write(json.dumps({"t": round(time.time(), 6), "stiffness": on}) + "\n")

    def disconnect(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None


def read_record(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(times from the first command, angles) of a record file."""
    t, a = [], []
    for line in Path(path).read_text().splitlines():
        d = json.loads(line)
        if "angles" in d:
            t.append(d["t"])
            a.append(d["angles"])
    times = np.array(t, dtype=float)
    return (times - times[0]) if len(times) else times, np.array(a, dtype=float).reshape(-1, N_JOINTS)
