"""Where the shared data folder is: ``$MEDGEST_SHARED``, else ``../shared`` beside
the repository (as CI and every developer machine lay it out)."""

from __future__ import annotations

import os
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def shared_dir() -> Path:
    env = os.environ.get("MEDGEST_SHARED")
    return Path(env) if env else REPO.parent / "shared"


def shared_data(*parts: str) -> Path:
    """A path under the shared data folder, e.g. shared_data("audio", "jfk.flac")."""
    return shared_dir().joinpath("data", *parts)
