"""Motion backends behind one small interface, chosen by name (style.md #1).

``create(name, settings)`` imports the backend's module only when it is asked for,
so the robot host never imports PyBullet and the simulator host never imports qi.
"""

from __future__ import annotations

from typing import Any

from common.registry import load
from services.motion.backends.base import Backend, BackendError, BackendTimeout

#: backend name -> "module:Class"; each class builds itself with ``from_settings``
REGISTRY: dict[str, str] = {
    "pybullet": "services.motion.backends.sim:PyBulletBackend",
    "naoqi": "services.motion.backends.naoqi:NaoqiBackend",
    "record": "services.motion.backends.record:RecordBackend",
}


def create(name: str, settings: Any) -> Backend:
    return load(REGISTRY, name, "motion backend").from_settings(settings)


__all__ = ["Backend", "BackendError", "BackendTimeout", "REGISTRY", "create"]
