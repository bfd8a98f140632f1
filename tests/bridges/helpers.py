"""``medgest bridge ...`` on a fresh parser, as apps.cli.main runs it (errors on stdout)."""

from __future__ import annotations

import argparse

from apps.bridges import cli
from common.cliargs import UsageError


def medgest(*argv: str) -> int:
    """What apps.cli.main does, with only the bridge commands registered."""
    p = argparse.ArgumentParser(prog="medgest")
    cli.register(p.add_subparsers(dest="command"))
    args = p.parse_args(["bridge", *argv])
    try:
        return int(args.func(args) or 0)
    except UsageError as exc:
        print(f"medgest bridge: {exc}")
        return 2
