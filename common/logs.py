"""Logging set-up, called once from a ``main()``; modules use ``logging.getLogger(__name__)``."""
from __future__ import annotations

import logging
import os
import sys


def setup_logging(level: str | None = None, service: str = "medgest") -> None:
    lvl = (level or os.environ.get("MEDGEST_LOG", "INFO")).upper()
    logging.basicConfig(
        level=getattr(logging, lvl, logging.INFO),
        stream=sys.stderr,
        format=f"%(asctime)s %(levelname)s {service} %(name)s: %(message)s",
        force=True,
    )
