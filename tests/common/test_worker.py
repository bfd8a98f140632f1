"""The worker loop every node runs (common.service.work): each item handled once, a
failure counted and logged without ending the loop, the longest item kept, idle work
run when nothing came; and the newest-only mailbox."""

from __future__ import annotations

import logging
import queue
import threading
import time
from collections import Counter
from typing import Any

from common.service import Latest, from_queue, start_worker, work


class _Counters:
    """The part of common.bus.Bus the worker uses: its counters."""

    def __init__(self) -> None:
        self.counters: Counter[str] = Counter()

    def count(self, name: str, n: int = 1) -> None:
        self.counters[name] += n

    def note_max(self, name: str, value: int) -> None:
        self.counters[name] = max(self.counters[name], value)


def _bus() -> Any:
    return _Counters()


def test_a_failing_item_is_counted_and_logged_and_the_next_one_still_handled(caplog):
    q: queue.Queue[int] = queue.Queue()
    bus, stop, seen = _bus(), threading.Event(), []

    def handle(i: int) -> None:
        if i == 2:
            raise RuntimeError("boom")
        seen.append(i)
        if i == 4:
            stop.set()

    for i in (1, 2, 3, 4):
        q.put(i)
    with caplog.at_level(logging.ERROR):
        work(from_queue(q), handle, bus, stop, describe=lambda i: f"item {i}", errors="item_errors")
    assert seen == [1, 3, 4]
    assert bus.counters["item_errors"] == 1
    assert any(r.getMessage() == "item 2 failed" and r.exc_info for r in caplog.records)


def test_the_longest_item_is_kept_in_the_busy_counter():
    q: queue.Queue[float] = queue.Queue()
    bus, stop = _bus(), threading.Event()
    for s in (0.0, 0.12, 0.01):
        q.put(s)

    def handle(s: float) -> None:
        time.sleep(s)
        if q.empty():
            stop.set()

    work(from_queue(q), handle, bus, stop, describe=str, busy="slow_ms")
    assert 120 <= bus.counters["slow_ms"] < 1000


def test_idle_work_runs_when_nothing_comes_and_its_failure_does_not_end_the_loop():
    bus, stop, calls = _bus(), threading.Event(), []

    def idle() -> None:
        calls.append(1)
        if len(calls) == 1:
            raise OSError("disk gone")
        if len(calls) == 3:
            stop.set()

    work(from_queue(queue.Queue()), lambda _: None, bus, stop, describe=str, idle=idle, poll_s=0.01)
    assert len(calls) == 3 and bus.counters["handler_errors"] == 1


def test_start_worker_runs_the_loop_on_a_named_daemon_thread_until_stop():
    q: queue.Queue[str] = queue.Queue()
    bus, stop, done = _bus(), threading.Event(), threading.Event()
    t = start_worker("w-test", from_queue(q), lambda _: done.set(), bus, stop, describe=str, poll_s=0.01)
    assert t.name == "w-test" and t.daemon
    q.put("x")
    assert done.wait(2.0)
    stop.set()
    t.join(2.0)
    assert not t.is_alive()


def test_latest_keeps_only_the_newest_item_and_counts_the_skipped():
    box: Latest[int] = Latest()
    assert box.take(0.01) is None
    for i in range(3):
        box.put(i)
    assert box.take(0.01) == 2 and box.skipped == 2
    assert box.take(0.01) is None
