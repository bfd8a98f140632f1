"""Fixtures of the console tests: the real motion arbiter (record backend) on a real
zenoh bus, and a console state fed from it by the bus adapter."""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from apps.console.live import LiveBus
from apps.console.model import ConsoleState
from common.bus import Bus, TransportConfig
from tests.browser import CHROMIUM, CHROMIUM_ARGS
from tests.conftest import wait_matched


def wait_until(cs: ConsoleState, pred: Callable[[], bool], timeout: float = 15.0) -> bool:
    """Wait on the state's change notifications (and its 0.1 s ticks) for ``pred``."""
    cv = threading.Condition()

    def wake() -> None:
        with cv:
            cv.notify_all()

    cs.add_listener(wake)
    try:
        with cv:
            return cv.wait_for(pred, timeout)
    finally:
        cs.remove_listener(wake)


@dataclass
class Chain:
    arbiter_bus: Bus  #: the arbiter's; tests publish sentences and labels on it as upstream services would
    console_bus: Bus
    state: ConsoleState
    live: LiveBus
    stop: threading.Event
    thread: threading.Thread

    def stop_arbiter(self) -> None:
        self.stop.set()
        self.thread.join(10)


@pytest.fixture
def chain(endpoint: str, tmp_path) -> Iterator[Chain]:
    from common import keys
    from services.motion.config import Settings
    from services.motion.node import run

    settings = Settings(backend="record", record_path=str(tmp_path / "sent.jsonl"), state_hz=10, journal=False)
    a = Bus(TransportConfig(listen=[endpoint]), "motion")
    b = Bus(TransportConfig(connect=[endpoint]), "console")
    with a, b:
        a.announce()
        stop = threading.Event()
        th = threading.Thread(target=run, args=(settings, a, stop), daemon=True)
        th.start()
        cs = ConsoleState(["pepper1"], command_timeout_s=1.5)
        live = LiveBus(b, cs).start()
        wait_matched(b, keys.key("pepper1", keys.MOTION_COMMAND))
        try:
            yield Chain(a, b, cs, live, stop, th)
        finally:
            live.close()
            stop.set()
            th.join(10)


ARTIFACTS = Path(__file__).parents[2] / "build" / "test-artifacts" / "console"


@pytest.fixture
def browser(tmp_path) -> Iterator[object]:
    """A fresh headless chromium profile driven by playwright (Debian's chromium, never a download)."""
    if not Path(CHROMIUM).is_file():
        pytest.fail(f"{CHROMIUM} is missing: deploy/setup.sh installs Debian's chromium for these tests")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"),
            executable_path=CHROMIUM,
            headless=True,
            args=CHROMIUM_ARGS,
            viewport={"width": 1400, "height": 1000},
        )
        try:
            yield context
        finally:
            context.close()


def artifact(name: str) -> Path:
    """Where a test saves what a person may want to look at (build/ is not committed)."""
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS / name
