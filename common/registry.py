"""Parts chosen by name (style.md #1): a registry maps each name to "module:attribute",
and the module is imported only when that name is asked for, so a host never loads the
libraries of parts it does not run."""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import Any


def load(registry: Mapping[str, str], name: str, what: str) -> Any:
    """The attribute ``registry[name]`` names; ValueError listing the accepted names for
    an unknown one (``what`` says what kind of part it is)."""
    try:
        target = registry[name]
    except KeyError:
        raise ValueError(f"unknown {what} {name!r}; accepted: {', '.join(registry)}") from None
    module, attr = target.split(":")
    return getattr(importlib.import_module(module), attr)
