"""The ``medgest`` command: one entry point, a subcommand per service and tool.

Each ``services/<name>/cli.py`` (and each app module: bridges, tools, secure, dataset, demo) exposes
``register(subparsers)``; those modules import only the standard library and
common/ at the top, so ``medgest --help`` stays fast and heavy models load only
when a command runs. Every handler returns an exit code; expected errors print one
line and return non-zero (2 for bad input), never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.metadata
import sys
import tomllib
from pathlib import Path

from common.cliargs import UsageError

#: (module with register()) in the order they appear in --help
COMMAND_MODULES = (
    "services.asr.cli",
    "services.gsd.cli",
    "services.mimic.cli",
    "services.sgen.cli",
    "services.motion.cli",
    "apps.bridges.cli",
    "apps.dataset",
    "apps.tools",
    "apps.secure",
    "apps.demo.cli",
    "apps.console.cli",
    "apps.study.cli",
)


def version() -> str:
    """The installed package's version; pyproject.toml's when medgest is not installed."""
    try:
        return importlib.metadata.version("medgest")
    except importlib.metadata.PackageNotFoundError:
        pyproject = Path(__file__).resolve().parents[1] / "pyproject.toml"
        try:
            return str(tomllib.loads(pyproject.read_text())["project"]["version"])
        except (OSError, KeyError, tomllib.TOMLDecodeError):
            return "unknown"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="medgest", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"medgest {version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for mod in COMMAND_MODULES:
        importlib.import_module(mod).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    func = getattr(args, "func", None)
    if func is None:
        parser.parse_args([*(argv if argv is not None else sys.argv[1:]), "--help"])
        return 2
    try:
        return int(func(args) or 0)
    except UsageError as exc:
        print(f"medgest {args.command}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
