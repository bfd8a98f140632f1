"""The backend a gsd Settings names (services.gsd.BACKENDS). Each is imported only when
asked for, so the embedded one never imports ollama and the ollama one never loads
onnxruntime."""

from __future__ import annotations

from common.registry import load
from services.gsd import BACKENDS
from services.gsd.backend import Backend
from services.gsd.config import Settings


def make_backend(name: str, settings: Settings) -> Backend:
    return load(BACKENDS, name, "backend")(settings)
