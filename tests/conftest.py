"""Shared fixtures: two real zenoh peers on 127.0.0.1 with scouting off."""

from __future__ import annotations

import os
import threading
from collections.abc import Iterator

import pytest

from apps.demo.procs import free_port
from common.bus import Bus, TransportConfig, has_subscribers


@pytest.fixture
def endpoint() -> str:
    return f"tcp/127.0.0.1:{free_port()}"


@pytest.fixture
def bus_pair(endpoint: str) -> Iterator[tuple[Bus, Bus]]:
    """(a, b): a listens, b connects; both for robot pepper1. Wait on events, not sleeps."""
    a = Bus(TransportConfig(listen=[endpoint]), "test-a")
    b = Bus(TransportConfig(connect=[endpoint]), "test-b")
    with a, b:
        yield a, b


class Collector:
    """A handler that stores messages and lets a test wait for a count."""

    def __init__(self) -> None:
        self.items: list = []
        self._cv = threading.Condition()

    def __call__(self, msg) -> None:
        with self._cv:
            self.items.append(msg)
            self._cv.notify_all()

    def wait_for(self, n: int, timeout: float = 10.0) -> list:
        with self._cv:
            self._cv.wait_for(lambda: len(self.items) >= n, timeout)
            return list(self.items)


@pytest.fixture
def collector() -> Collector:
    return Collector()


def wait_matched(bus: Bus, key: str, timeout: float = 5.0) -> None:
    """Block until a subscriber for ``key`` is seen by ``bus`` (a publisher's matching status)."""
    pub = bus.session.declare_publisher(key)
    try:
        done = threading.Event()
        import time

        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not has_subscribers(pub):
            done.wait(0.01)
    finally:
        pub.undeclare()


@pytest.fixture(autouse=True)
def _isolated_logging():
    """Commands run in-process call setup_logging(); give each test the root logger it found."""
    import logging

    root = logging.getLogger()
    handlers, level = list(root.handlers), root.level
    yield
    root.handlers[:] = handlers
    root.setLevel(level)


@pytest.fixture(scope="session", autouse=True)
def _session_state_dir(tmp_path_factory) -> Iterator[None]:
    """Services started by module- or session-wide fixtures keep their restart state
    (the arbiter's journal) in this run's own folder, never the user's."""
    old = os.environ.get("MEDGEST_STATE_DIR")
    os.environ["MEDGEST_STATE_DIR"] = str(tmp_path_factory.mktemp("state"))
    yield
    if old is None:
        os.environ.pop("MEDGEST_STATE_DIR", None)
    else:
        os.environ["MEDGEST_STATE_DIR"] = old


@pytest.fixture(autouse=True)
def _own_state_dir(tmp_path_factory, monkeypatch) -> None:
    """Each test (and every service it starts) keeps its restart state apart."""
    monkeypatch.setenv("MEDGEST_STATE_DIR", str(tmp_path_factory.mktemp("state")))
