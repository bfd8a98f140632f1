"""``medgest console``: the operator console in the browser (apps/console/README.md).

Standard library and common/ at the top; the web stack loads only when it runs."""

from __future__ import annotations

import argparse
import sys

from common.cliargs import UsageError


def register(sub: argparse._SubParsersAction) -> None:
    from common.cliargs import add_bus_args

    p = sub.add_parser(
        "console",
        help="the operator console in the browser: utterances, arbiter, joints, camera, E-STOP",
        description="A local web page per robot: services alive, utterances with their labels and outcomes, "
        "the arbiter's state, the joints as a stick figure, the camera, and the operator commands of "
        "`medgest motion`. Loopback by default; any other address needs a token or TLS with client "
        "certificates ([console] table of --settings).",
        conflict_handler="resolve",
    )
    add_bus_args(p)  # the transport of every bus tool; --listen and --robot are the console's own, below
    p.add_argument(
        "--listen", default=None, metavar="HOST:PORT", help="address of the web page (default 127.0.0.1:8080)"
    )
    p.add_argument(
        "--robot", action="extend", nargs="+", default=None, metavar="ID", help="robot id(s) to follow (repeatable)"
    )
    p.add_argument("--replay", default=None, metavar="F.mcap", help="show a recording on a timeline instead of the bus")
    p.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="FIELD=VALUE", help="override one setting"
    )
    p.add_argument("--log-level", default=None, help="DEBUG, INFO, WARNING (default INFO)")
    p.set_defaults(func=cmd_console)


def _settings(args: argparse.Namespace):
    from pydantic import ValidationError

    from apps.console.settings import ConsoleSettings
    from common.settings import SettingsError, describe_error, load_settings

    try:
        s = load_settings(ConsoleSettings, "console", args.settings, args.overrides)
        flags = {k: v for k, v in (("listen", args.listen), ("robots", args.robot)) if v is not None}
        return ConsoleSettings.model_validate({**s.model_dump(exclude_unset=True), **flags}) if flags else s
    except SettingsError as exc:
        raise UsageError(str(exc)) from None
    except ValidationError as exc:
        raise UsageError(describe_error(ConsoleSettings, exc, "console")) from None


def cmd_console(args: argparse.Namespace) -> int:
    try:
        from apps.console import app
    except ImportError as exc:
        raise UsageError(
            f"the console needs its packages: pip install -e '.[console]' ({exc.name} is missing)"
        ) from None
    from common.cliargs import host_transport
    from common.logs import setup_logging

    setup_logging(args.log_level, "console")
    settings = _settings(args)

    def say(line: str) -> None:
        print(line, flush=True)

    try:
        if args.replay:
            from apps.console.replay import load, robots_in
            from common.recording import RecordingError

            try:
                entries, skipped = load(args.replay)
            except RecordingError as exc:
                raise UsageError(str(exc)) from None
            if not entries:
                raise UsageError(f"{args.replay}: no medgest message to show")
            robots = settings.robots or robots_in(entries) or ["pepper1"]
            app.run_replay(settings, entries, skipped, args.replay, robots, say)
            return 0
        first = argparse.Namespace(**{**vars(args), "robot": settings.robots[0] if settings.robots else None})
        transport = host_transport(first)
        if transport.robot == "*":
            raise UsageError("the console follows named robots: give --robot ID [ID ...], not '*'")
        app.run_live(settings, transport, settings.robots or [transport.robot], say)
    except OSError as exc:
        raise UsageError(f"cannot listen on {settings.listen}: {exc.strerror or exc}") from None
    except ConnectionError as exc:
        print(f"medgest console: {exc}", file=sys.stderr)
        return 1
    return 0
