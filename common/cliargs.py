"""What every command line of medgest shares: the usage error a handler raises, the
``--settings HOST.toml``, ``--set FIELD=VALUE`` and ``--json OUT`` flags (declared here
only; ``--json`` means the same everywhere: the command's result as JSON, to the file OUT
or to standard output for ``-``), the bus flags, and the transport they make. Standard library at the
top, so ``medgest --help`` stays fast.

A handler raises :class:`UsageError` for bad input; ``medgest`` prints it as one line
and exits 2, never with a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any


class UsageError(Exception):
    """Raised by a handler for bad input; printed as one line, exit 2."""


def add_settings_file_arg(p: argparse.ArgumentParser, sets: str) -> None:
    """``--settings FILE``: a TOML host file (deploy/hosts/); ``sets`` says what it sets."""
    p.add_argument("--settings", default=None, metavar="FILE", help=f"TOML host file (deploy/hosts/); {sets}")


def add_set_arg(p: argparse.ArgumentParser, help: str = "override one setting (repeatable)") -> None:
    """``--set FIELD=VALUE`` (repeatable), collected in ``args.overrides``."""
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="FIELD=VALUE", help=help)


def add_settings_args(p: argparse.ArgumentParser, table: str = "<service>") -> None:
    """``--settings FILE`` (its ``[table]`` sets this command) and ``--set FIELD=VALUE``."""
    add_settings_file_arg(p, f"its [{table}] table sets this service")
    add_set_arg(p)


def add_json_arg(p: argparse.ArgumentParser, what: str, required: bool = False) -> None:
    """``--json OUT`` into ``args.json_out``; optional ones default to ``-`` when given bare."""
    help = f"write {what} as JSON to OUT (-: standard output, instead of the text)"
    if required:
        p.add_argument("--json", dest="json_out", metavar="OUT", required=True, help=help)
    else:
        p.add_argument("--json", dest="json_out", metavar="OUT", nargs="?", const="-", default=None, help=help)


def write_json(out: str, obj: Any) -> None:
    """``obj`` as indented JSON to the file ``out`` (its folder made), or stdout for ``-``."""
    text = json.dumps(obj, indent=2) + "\n"
    if out == "-":
        sys.stdout.write(text)
        return
    try:
        path = Path(out)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    except OSError as exc:
        raise UsageError(f"cannot write {out}: {exc.strerror or exc}") from None


def add_bus_args(p: argparse.ArgumentParser, table: str = "transport") -> None:
    from common.bus import add_transport_args

    add_transport_args(p)
    add_settings_file_arg(p, f"its [{table}] table sets the transport, flags override it")


def host_transport(args: argparse.Namespace, table: str = "transport"):
    """The transport of a tool: its ``table`` of ``--settings`` (if given), then flags."""
    from pydantic import ValidationError

    from common.bus import TransportConfig, transport_from_args
    from common.settings import SettingsError, describe_error, read_host_file

    settings = getattr(args, "settings", None)
    try:
        base = read_host_file(settings).get(table)
    except SettingsError as exc:
        raise UsageError(str(exc)) from None
    if settings is not None and base is None and table == "router":
        raise UsageError(f"{settings} has no [router] table (this host's router: deploy/hosts/)")
    if base is not None and not isinstance(base, dict):
        raise UsageError(f"[{table}] in {settings} must be a table")
    if table == "router":
        base = {"mode": "router", **(base or {})}
    try:
        return transport_from_args(args, base)
    except ValidationError as exc:
        raise UsageError(describe_error(TransportConfig, exc, table)) from None
