"""The one small interface every classifier implements, and the factory that picks
one by name from Settings (style.md #1). Backends are imported late, so the embedded
one never imports ollama and the ollama one never loads onnxruntime."""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from services.gsd import BACKENDS

if TYPE_CHECKING:
    from services.gsd.config import Settings

LABELS = ("CONSENT", "INSTRUCTION", "NEITHER")
UNKNOWN = "UNKNOWN"


@dataclass(frozen=True)
class Prediction:
    label: str  #: one of LABELS, or UNKNOWN (with a reason)
    confidence: float  #: in [0, 1]
    backend: str  #: which backend decided (cascade reports embedded or ollama)
    model: str  #: the model behind it, with its version / weights id
    reason: str = ""  #: why UNKNOWN, or a note on the input (a truncation)


@runtime_checkable
class Backend(Protocol):
    name: str

    def classify(self, text: str, context: str = "") -> Prediction:
        """Label ``text``; ``context`` is the same speaker's sentence before it ("" if none),
        which a backend may read or ignore."""
        ...


class BackendError(RuntimeError):
    """A backend cannot answer (server unreachable, model missing); one line."""


def make_backend(name: str, settings: Settings) -> Backend:
    try:
        target = BACKENDS[name]
    except KeyError:
        raise ValueError(f"unknown backend {name!r}; accepted: {', '.join(BACKENDS)}") from None
    module, func = target.split(":")
    return getattr(importlib.import_module(module), func)(settings)
