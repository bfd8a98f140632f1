"""Motion backends behind one small interface, chosen by name (style.md #1).

``create(name, settings)`` imports the backend's module only when it is asked for,
so the robot host never imports PyBullet and the simulator host never imports qi.
"""

from __future__ import annotations

import importlib
from typing import Any

from services.motion.backends.base import Backend, BackendError, BackendTimeout

#: backend name -> "module:Class"; each class builds itself with ``from_settings``
REGISTRY: dict[str, str] = {
    "pybullet": "services.motion.backends.sim:PyBulletBackend",
    "naoqi": "services.motion.backends.naoqi:NaoqiBackend",
    "record": "services.motion.backends.record:RecordBackend",
}


def create(name: str, settings: Any) -> Backend:
    try:
        target = REGISTRY[name]
    except KeyError:
        raise ValueError(f"unknown motion backend {name!r}; accepted: {', '.join(REGISTRY)}") from None
    module, cls = target.split(":")
    return getattr(importlib.import_module(module), cls).from_settings(settings)


__all__ = ["Backend", "BackendError", "BackendTimeout", "REGISTRY", "create"]
