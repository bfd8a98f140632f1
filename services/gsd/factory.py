"""The backend a gsd Settings names (services.gsd.BACKENDS). Each is imported only when
asked for, so the embedded one never imports ollama and the ollama one never loads
onnxruntime."""

from __future__ import annotations

import importlib

from services.gsd import BACKENDS
from services.gsd.backend import Backend
from services.gsd.config import Settings


def make_backend(name: str, settings: Settings) -> Backend:
    try:
        target = BACKENDS[name]
    except KeyError:
        raise ValueError(f"unknown backend {name!r}; accepted: {', '.join(BACKENDS)}") from None
    module, func = target.split(":")
    return getattr(importlib.import_module(module), func)(settings)
