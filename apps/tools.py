"""Bus tools: ``medgest status``, ``record``, ``replay`` and ``router``.

Each takes the transport flags of every service and ``--settings FILE``, a host file
of deploy/hosts/: status, record and replay join the bus as that host's services do
(its ``[transport]`` table), the router runs as that host's router (its ``[router]``
table: endpoints, TLS, access control, lease). Flags override the file.
"""

from __future__ import annotations

import argparse
import logging
import sys
import threading
import time

from common import keys
from common.bus import Bus, has_subscribers
from common.cliargs import UsageError, add_bus_args, add_json_arg, host_transport, write_json
from common.logs import setup_logging
from common.presence import alive_services
from common.service import install_stop_handlers

log = logging.getLogger(__name__)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("status", help="list the medgest services alive on the bus, per robot")
    add_bus_args(p)
    add_json_arg(p, "the services alive per robot")
    p.add_argument("--timeout", type=float, default=1.5, help="seconds to wait for answers")
    p.set_defaults(func=cmd_status)

    p = sub.add_parser("record", help="record bus traffic into an MCAP file")
    add_bus_args(p)
    p.add_argument("--out", required=True, help="output .mcap file")
    p.add_argument(
        "keyexprs",
        nargs="*",
        default=None,
        metavar="KEYEXPR",
        help="key expressions to record (default: every stream and service state of --robot, "
        "'*' for every robot; what a site router's ACL lets this host read)",
    )
    p.add_argument("--duration", type=float, default=None, help="stop after S seconds (default: on signal)")
    p.add_argument(
        "--foxglove",
        default=None,
        metavar="F.mcap",
        help="also write the recording in Foxglove's schemas here when it ends (apps/console/README.md)",
    )
    p.set_defaults(func=cmd_record)

    p = sub.add_parser("replay", help="publish an MCAP recording back with its original timing")
    add_bus_args(p)
    p.add_argument("file", help=".mcap file made by medgest record")
    p.add_argument("--speed", type=float, default=1.0, help="time factor (2 = twice as fast, 0 = no waits)")
    p.add_argument("--topic", action="append", default=None, help="only this key (repeatable)")
    p.add_argument(
        "--wait-subscribers",
        type=float,
        default=2.0,
        help="seconds to wait for a subscriber of the first key before starting",
    )
    p.set_defaults(func=cmd_replay)

    p = sub.add_parser("router", help="run a zenoh router (Python-hosted) for a LAN")
    add_bus_args(p, "router")
    p.set_defaults(func=cmd_router)


def record_keys(robot: str) -> list[str]:
    """What ``medgest record`` records by default: one key expression per stream of
    ``robot`` ("*": every robot) and the service states. A site router's access
    control matches each against the host's role, so the host records every stream
    it may read; a single medgest/** would match no rule and be denied as a whole."""
    out = [keys.key(robot, s) for s in keys.STREAMS if s != keys.SGEN_BVH]
    return [*out, f"{keys.key(robot, keys.SGEN_BVH)}/*", keys.state_key(robot, "*")]


def cmd_status(args: argparse.Namespace) -> int:
    setup_logging("WARNING", "status")
    t = host_transport(args)
    with Bus(t, "status") as bus:
        alive = alive_services(bus, args.timeout, robot=args.robot or keys.ANY_ROBOT)
    if args.json_out:
        write_json(args.json_out, {"robots": alive})
    if args.json_out == "-":
        return 0
    if not alive:
        print("no medgest service is alive on the bus")
    else:
        for robot in sorted(alive):
            print(f"{robot}:")
            for svc in sorted(alive[robot]):
                n = len(alive[robot][svc])
                print(f"  {svc}" + (f" (x{n})" if n > 1 else ""))
    return 0


def cmd_record(args: argparse.Namespace) -> int:
    from common.recording import McapRecorder

    setup_logging(None, "record")
    t = host_transport(args)
    exprs = args.keyexprs or record_keys(t.robot)
    if args.foxglove:
        from apps.console.cli import check_foxglove_out, foxglove_copy

        check_foxglove_out(args.out, args.foxglove)
    stop = threading.Event()
    install_stop_handlers(stop)
    try:
        rec = McapRecorder(args.out)
    except OSError as exc:
        raise UsageError(f"cannot write {args.out}: {exc.strerror}") from None
    with rec, Bus(t, "record") as bus:
        bus.announce()
        for expr in exprs:
            bus.subscribe_raw(expr, lambda s: rec.add(str(s.key_expr), s.payload.to_bytes()))
        log.info("recording %s into %s", ", ".join(exprs), args.out)
        stop.wait(args.duration)
    log.info("recorded %d messages into %s", rec.count, args.out)
    if args.foxglove:
        log.info("%s", foxglove_copy(args.out, args.foxglove))
    return 0


def cmd_replay(args: argparse.Namespace) -> int:
    from common.recording import RecordingError, read, replay

    setup_logging(None, "replay")
    if args.speed < 0:
        raise UsageError("--speed must be >= 0")
    t = host_transport(args)
    try:
        messages = list(read(args.file, args.topic))
    except RecordingError as exc:
        raise UsageError(str(exc)) from None
    stop = threading.Event()
    install_stop_handlers(stop)
    with Bus(t, "replay") as bus:
        if messages and args.wait_subscribers > 0:
            pub = bus.session.declare_publisher(messages[0].key)
            deadline = time.monotonic() + args.wait_subscribers
            while time.monotonic() < deadline and not has_subscribers(pub) and not stop.is_set():
                stop.wait(0.02)
            pub.undeclare()
        n = replay(messages, bus.publish_raw, args.speed, stop)
        time.sleep(0.2)  # let the last samples leave before the session closes
    print(f"replayed {n} of {len(messages)} messages", file=sys.stderr)
    return 0


def cmd_router(args: argparse.Namespace) -> int:
    setup_logging(None, "router")
    t = host_transport(args, "router")
    stop = threading.Event()
    install_stop_handlers(stop)
    with Bus(t, "router"):
        log.info(
            "router up, listening on %s%s%s",
            ", ".join(t.listen) or "zenoh defaults",
            f", connected to {', '.join(t.connect)}" if t.connect else "",
            f", TLS, access control for {', '.join(sorted(t.acl))}" if t.acl else ", TLS" if t.tls else "",
        )
        stop.wait()
    return 0
