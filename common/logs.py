"""Logging set-up, called once from a ``main()``; modules use ``logging.getLogger(__name__)``."""

from __future__ import annotations

import logging
import os
import sys


class _StderrHandler(logging.StreamHandler):
    """Writes to whatever ``sys.stderr`` is now (not the one seen at set-up), so a
    command run in-process -- by a test capturing stderr, say -- never logs to a closed stream."""

    @property
    def stream(self):
        return sys.stderr

    @stream.setter
    def stream(self, _value) -> None:
        pass


def setup_logging(level: str | None = None, service: str = "medgest") -> None:
    lvl = (level or os.environ.get("MEDGEST_LOG", "INFO")).upper()
    handler = _StderrHandler()
    handler.setFormatter(logging.Formatter(f"%(asctime)s %(levelname)s {service} %(name)s: %(message)s"))
    logging.basicConfig(level=getattr(logging, lvl, logging.INFO), handlers=[handler], force=True)
