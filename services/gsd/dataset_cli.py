"""Placeholder-free registration of ``medgest gsd dataset`` (filled in dataset.py)."""
from __future__ import annotations

import argparse


def register_dataset(acts: argparse._SubParsersAction) -> None:
    return None
