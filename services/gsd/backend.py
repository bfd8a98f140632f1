"""The one small interface every classifier implements (style.md #1); services.gsd.factory
picks one by name."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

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
