"""``medgest console``: the operator console in the browser (apps/console/README.md).

Standard library and common/ at the top; the web stack loads only when it runs."""

from __future__ import annotations

import argparse
import sys
import threading

from common.cliargs import UsageError


def register(sub: argparse._SubParsersAction) -> None:
    from common.cliargs import add_bus_args, add_set_arg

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
        "--demo",
        default=None,
        metavar="DIR",
        help="run the one-machine demo chain into DIR with the console on it, both kept up after the sentences",
    )
    add_set_arg(p, "override one [console] setting (repeatable)")
    p.add_argument("--log-level", default=None, help="DEBUG, INFO, WARNING (default INFO)")
    p.set_defaults(func=cmd_console)

    f = sub.add_parser("foxglove", help="recordings and the live bus in Foxglove's schemas (MCAP, WebSocket)")
    acts = f.add_subparsers(dest="action", metavar="ACTION")
    acts.required = True
    c = acts.add_parser("convert", help="write a medgest recording as an MCAP file Foxglove decodes")
    c.add_argument("recording", metavar="IN.mcap", help="made by medgest record")
    c.add_argument("--out", required=True, metavar="OUT.mcap")
    c.set_defaults(func=cmd_foxglove_convert)
    s = acts.add_parser(
        "serve",
        help="serve the live bus over the Foxglove WebSocket protocol (loopback, read-only)",
        conflict_handler="resolve",
    )
    add_bus_args(s)
    s.add_argument(
        "--robot", action="extend", nargs="+", default=None, metavar="ID", help="robot id(s) to follow (repeatable)"
    )
    s.add_argument("--host", default="127.0.0.1", help="loopback address to serve on (default 127.0.0.1)")
    s.add_argument("--port", type=int, default=8765, help="WebSocket port (default 8765, 0: any free one)")
    s.set_defaults(func=cmd_foxglove_serve)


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
    from common.service import install_stop_handlers

    setup_logging(args.log_level, "console")
    settings = _settings(args)
    # uvicorn stops on SIGTERM/SIGINT and then raises the signal again for the handler it found:
    # this one, so the command ends with 0 and its finally blocks, not killed by the default handler
    install_stop_handlers(threading.Event())

    def say(line: str) -> None:
        print(line, flush=True)

    if args.demo:
        return _demo(args, settings)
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
        # --listen and --robot are the page's and the robots followed; the bus gets neither
        first = argparse.Namespace(
            **{**vars(args), "listen": None, "robot": settings.robots[0] if settings.robots else None}
        )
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


def _foxglove_missing() -> UsageError | None:
    try:
        import foxglove  # noqa: F401
    except ImportError:
        return UsageError("Foxglove output needs its package: pip install -e '.[console]' (foxglove-sdk)")
    return None


def check_foxglove_out(recording: str, out: str) -> None:
    """Before a conversion (or a recording with --foxglove): UsageError if it cannot be done."""
    from pathlib import Path

    if (err := _foxglove_missing()) is not None:
        raise err
    if Path(out).resolve() == Path(recording).resolve():
        raise UsageError("the Foxglove file must not be the recording itself")


def foxglove_copy(recording: str, out: str) -> str:
    """Convert ``recording`` into ``out``; the one line to print (UsageError on failure)."""
    from apps.console.app import jpeg
    from apps.console.foxglove import convert
    from common.recording import RecordingError

    check_foxglove_out(recording, out)
    try:
        n_in, n_out, bad = convert(recording, out, jpeg)
    except RecordingError as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise UsageError(f"cannot write {out}: {exc.strerror or exc}") from None
    skipped = f" ({bad} undecodable skipped)" if bad else ""
    return f"{recording}: {n_in} messages -> {n_out} Foxglove messages in {out}{skipped}"


def cmd_foxglove_convert(args: argparse.Namespace) -> int:
    from common.logs import setup_logging

    setup_logging("WARNING", "foxglove")
    print(foxglove_copy(args.recording, args.out))
    return 0


def cmd_foxglove_serve(args: argparse.Namespace) -> int:
    from apps.console.settings import is_loopback_host
    from common import keys
    from common.bus import Bus
    from common.cliargs import host_transport
    from common.logs import setup_logging
    from common.service import install_stop_handlers

    setup_logging(None, "foxglove")
    if (err := _foxglove_missing()) is not None:
        raise err
    if not is_loopback_host(args.host):
        raise UsageError(
            f"--host {args.host}: the Foxglove WebSocket has no login, so it serves on loopback only; "
            "reach it from another machine through an SSH tunnel"
        )
    if not 0 <= args.port < 65536:
        raise UsageError("--port must be 0-65535")
    robots = list(dict.fromkeys(args.robot or []))
    for r in robots:
        try:
            keys.check_robot(r)
        except ValueError as exc:
            raise UsageError(str(exc)) from None
    transport = host_transport(argparse.Namespace(**{**vars(args), "robot": robots[0] if robots else None}))
    if transport.robot == keys.ANY_ROBOT:
        raise UsageError("give --robot ID [ID ...], not '*'")
    from apps.console.foxglove_live import serve

    stop = threading.Event()
    install_stop_handlers(stop)
    try:
        with Bus(transport, "foxglove") as bus:
            serve(bus, robots or [transport.robot], args.host, args.port, stop, lambda line: print(line, flush=True))
    except ConnectionError as exc:
        print(f"medgest foxglove: {exc}", file=sys.stderr)
        return 1
    except RuntimeError as exc:  # the server could not listen
        raise UsageError(f"cannot serve on {args.host}:{args.port}: {exc}") from None
    return 0


def _demo(args: argparse.Namespace, settings) -> int:
    from pathlib import Path

    from apps.console.demo import ConsoleDemo
    from apps.demo.consultation import ConsultationError, build_track, load_lines
    from apps.demo.procs import Procs
    from common.paths import shared_dir
    from common.service import install_stop_handlers

    if args.replay:
        raise UsageError("--demo and --replay exclude each other")
    if settings.needs_token or settings.tls:
        raise UsageError("--demo serves the console on loopback only (its --listen), without a token or TLS")
    shared = shared_dir()
    video = shared / "data" / "video" / "raise_arm_thumbs_up.mp4"
    if not video.is_file():
        raise UsageError(f"camera clip {video} does not exist (the shared data folder: ../shared or $MEDGEST_SHARED)")
    out = Path(args.demo)
    (out / "logs").mkdir(parents=True, exist_ok=True)
    try:
        lines = build_track(load_lines(shared), out / "consultation.wav")
    except ConsultationError as exc:
        raise UsageError(str(exc)) from None
    stop = threading.Event()
    install_stop_handlers(stop)
    robot = settings.robots[0] if settings.robots else "pepper1"
    run = ConsoleDemo(
        out, robot, video, Procs(out / "logs"), settings.listen, stop, lambda line: print(line, flush=True)
    )
    return run.execute(lines, 180.0)
