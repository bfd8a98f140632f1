"""How the benchmark scripts end: the results as indented JSON on stdout, and in --out."""

from __future__ import annotations

import json
from pathlib import Path


def emit(results: dict, out: str | None) -> int:
    """Print ``results``; write them to ``out`` too when given. Returns the exit code (0)."""
    text = json.dumps(results, indent=2)
    print(text)
    if out:
        Path(out).write_text(text + "\n")
    return 0
