"""What every service process shares: the argument parser (transport + settings
flags), the ``main()`` that only parses, a stop event wired to SIGTERM/SIGINT,
the worker loop every node runs (``work`` / ``start_worker``: take an item, handle
it, keep the longest time one item took, count and log a failure and go on) with its
two mailboxes (``queue.Queue`` via ``from_queue``, and ``Latest``), and a periodic
ServiceState publisher.

A service provides ``Settings`` (a pydantic model) and ``run(settings, bus, stop)``;
``service_main`` does the rest, so ``python -m services.<name>`` and
``medgest <name> run`` behave the same.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import queue
import signal
import sys
import threading
import time
from collections.abc import Callable
from typing import Generic, TypeVar

from pydantic import BaseModel, ValidationError

from common import keys
from common.bus import Bus, TransportConfig, add_transport_args, transport_from_args
from common.cliargs import add_settings_args
from common.codec import encode
from common.logs import setup_logging
from common.messages import ServiceState
from common.settings import (
    SettingsError,
    describe_error,
    load_settings,
    read_host_file,
)

log = logging.getLogger(__name__)
S = TypeVar("S", bound=BaseModel)
T = TypeVar("T")
RunFn = Callable[[S, Bus, threading.Event], None]


def add_service_args(parser: argparse.ArgumentParser, table: str = "<service>") -> None:
    """The transport flags, ``--settings``/``--set`` (``table``: the settings table) and ``--log-level``."""
    add_transport_args(parser)
    add_settings_args(parser, table)
    parser.add_argument("--log-level", default=None, help="DEBUG, INFO, WARNING (default INFO)")


def add_service_parser(
    sub: argparse._SubParsersAction, name: str, help: str, run_help: str = "", description: str | None = None
) -> argparse._SubParsersAction:
    """``medgest <name>`` with its ``run`` action (the service: Settings from
    services.<name>.config and run() from services.<name>.node, imported only when it
    runs); returns the sub-actions so the service can add its own commands."""
    p = sub.add_parser(name, help=help, description=description)
    acts = p.add_subparsers(dest="action", metavar="ACTION")
    acts.required = True
    r = acts.add_parser("run", help=run_help or f"run the {name} service on the bus")
    add_service_args(r, name)
    r.set_defaults(func=lambda args: run_service(args, name))
    return acts


def run_service(args: argparse.Namespace, name: str) -> int:
    config = importlib.import_module(f"services.{name}.config")
    node = importlib.import_module(f"services.{name}.node")
    return run_from_args(args, name, config.Settings, node.run)


def build_parser(name: str, description: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=f"medgest {name} run", description=description)
    add_service_args(p, name)
    return p


def resolve(args: argparse.Namespace, name: str, model: type[S]) -> tuple[S, TransportConfig]:
    """Settings and transport from the parsed flags (raises SettingsError)."""
    host = read_host_file(args.settings)
    settings = load_settings(model, name, args.settings, args.overrides)
    try:
        transport = transport_from_args(args, host.get("transport"))
    except ValidationError as exc:
        raise SettingsError(describe_error(TransportConfig, exc, "transport")) from None
    return settings, transport


def install_stop_handlers(stop: threading.Event) -> None:
    def handler(signum: int, _frame: object) -> None:
        log.info("signal %d: stopping", signum)
        stop.set()

    signal.signal(signal.SIGTERM, handler)
    signal.signal(signal.SIGINT, handler)


def run_from_args(args: argparse.Namespace, name: str, model: type[S], run: RunFn) -> int:
    """Settings + bus from parsed flags, then ``run``; returns the exit code."""
    setup_logging(getattr(args, "log_level", None), name)
    try:
        settings, transport = resolve(args, name, model)
    except SettingsError as exc:
        print(f"medgest {name}: {exc}", file=sys.stderr)
        return 2
    stop = threading.Event()
    install_stop_handlers(stop)
    try:
        with Bus(transport, name) as bus:
            bus.announce()
            log.info("%s running for robot %s (%s)", name, transport.robot, settings)
            run(settings, bus, stop)
    except ConnectionError as exc:
        print(f"medgest {name}: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        pass
    log.info("%s stopped", name)
    return 0


def service_main(name: str, model: type[S], run: RunFn, argv: list[str] | None = None, description: str = "") -> int:
    """``python -m services.<name>``: parse flags and call ``run_from_args``."""
    args = build_parser(name, description or f"the medgest {name} service").parse_args(argv)
    return run_from_args(args, name, model, run)


class StatePublisher:
    """Publishes the service's counters on medgest/<robot>/state/<service> every period."""

    def __init__(self, bus: Bus, period_s: float = 1.0, extra: Callable[[], dict] | None = None):
        self.bus, self.period_s, self.extra = bus, period_s, extra
        self._robot = bus.robot if bus.robot != keys.ANY_ROBOT else "all"

    def publish_once(self) -> None:
        msg = ServiceState(
            robot=self._robot,
            service=self.bus.service,
            counters=self.bus.snapshot(),
            last_reject=self.bus.last_reject,
            info=(self.extra() if self.extra else {}),
        )
        self.bus.session.put(keys.state_key(self._robot, self.bus.service), encode(msg))

    def loop(self, stop: threading.Event) -> None:
        while not stop.wait(self.period_s):
            try:
                self.publish_once()
            except Exception:
                if stop.is_set():
                    return
                log.exception("cannot publish state")

    def start(self, stop: threading.Event) -> threading.Thread:
        t = threading.Thread(target=self.loop, args=(stop,), name="state", daemon=True)
        t.start()
        return t


def from_queue(q: queue.Queue[T]) -> Callable[[float], T | None]:
    """``take`` for ``work``: the next item of ``q``, or None after ``timeout`` s."""

    def take(timeout: float) -> T | None:
        try:
            return q.get(timeout=timeout)
        except queue.Empty:
            return None

    return take


class Latest(Generic[T]):
    """A one-slot mailbox for streams where only the newest item matters (camera
    frames): ``put`` replaces an unread item (counted in ``skipped``)."""

    def __init__(self) -> None:
        self._item: T | None = None
        self._cv = threading.Condition()
        self.skipped = 0

    def put(self, item: T) -> None:
        with self._cv:
            if self._item is not None:
                self.skipped += 1
            self._item = item
            self._cv.notify()

    def take(self, timeout: float) -> T | None:
        with self._cv:
            self._cv.wait_for(lambda: self._item is not None, timeout)
            item, self._item = self._item, None
            return item


def note_busy(bus: Bus, counter: str, t0: float) -> None:
    """Keep in the counter ``counter`` the longest time (ms since perf_counter ``t0``)."""
    bus.note_max(counter, int((time.perf_counter() - t0) * 1000.0))


def work(
    take: Callable[[float], T | None],
    handle: Callable[[T], None],
    bus: Bus,
    stop: threading.Event,
    *,
    describe: Callable[[T], str],
    logger: logging.Logger = log,
    errors: str = "handler_errors",
    busy: str = "busy_max_ms",
    idle: Callable[[], None] | None = None,
    poll_s: float = 0.1,
) -> None:
    """Until ``stop``: take the next item (None after ``poll_s``: run ``idle``), hand it
    to ``handle``, keep the longest time one item kept the worker in
    the counter ``busy``; a failure is counted in the counter ``errors`` and logged
    on ``logger`` as "<describe(item)> failed", and the loop goes on."""
    while not stop.is_set():
        item = take(poll_s)
        if item is None:
            if idle is not None:
                try:
                    idle()
                except Exception:
                    bus.count(errors)
                    logger.exception("idle work failed")
            continue
        t0 = time.perf_counter()
        try:
            handle(item)
        except Exception:
            bus.count(errors)
            logger.exception("%s failed", describe(item))
        finally:
            note_busy(bus, busy, t0)


def start_worker(
    name: str, take: Callable[[float], T | None], handle: Callable[[T], None], bus: Bus, stop: threading.Event, **kw
) -> threading.Thread:
    """``work`` on a daemon thread called ``name``, started."""
    t = threading.Thread(target=work, args=(take, handle, bus, stop), kwargs=kw, name=name, daemon=True)
    t.start()
    return t
