"""Where the shared data folder is: ``$MEDGEST_SHARED``, else ``../shared`` beside
the repository (as CI and every developer machine lay it out); and where models
assembled from registry packages go: ``$MEDGEST_MODELS_DIR``, else ``~/.cache/medgest/models``."""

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


def models_dir(explicit: str | Path | None = None) -> Path:
    if explicit:
        return Path(explicit).expanduser()
    env = os.environ.get("MEDGEST_MODELS_DIR")
    return Path(env).expanduser() if env else Path.home() / ".cache" / "medgest" / "models"
