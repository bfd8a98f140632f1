"""Child processes of a local run (the demo, the console's chain): started with their
logs, stopped with SIGTERM then SIGKILL; a free loopback port; a polling wait."""

from __future__ import annotations

import logging
import os
import signal
import socket
import subprocess
import threading
import time
from collections.abc import Callable
from pathlib import Path

log = logging.getLogger(__name__)
SERVICES = ("motion", "mimic", "sgen", "gsd", "asr")
REPO = Path(__file__).resolve().parent.parent.parent


def accepts(port: int) -> bool:
    """Whether something listens on loopback ``port`` (a router that is up)."""
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=0.2):
            return True
    except OSError:
        return False


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Procs:
    """Child processes with their logs; stopped with SIGTERM, then SIGKILL."""

    def __init__(self, logdir: Path):
        self.logdir = logdir
        self.procs: dict[str, subprocess.Popen] = {}

    def start(self, name: str, argv: list[str]) -> subprocess.Popen:
        fh = open(self.logdir / f"{name}.log", "wb")
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        proc = subprocess.Popen(argv, stdout=fh, stderr=subprocess.STDOUT, cwd=REPO, env=env, start_new_session=True)
        fh.close()
        self.procs[name] = proc
        log.info("started %s (pid %d)", name, proc.pid)
        return proc

    def dead(self) -> list[str]:
        return [n for n, p in self.procs.items() if p.poll() is not None and p.returncode != 0]

    def stop(self, name: str, timeout: float = 10.0) -> int | None:
        p = self.procs.get(name)
        if p is None or p.poll() is not None:
            return p.returncode if p else None
        p.send_signal(signal.SIGTERM)
        try:
            return p.wait(timeout)
        except subprocess.TimeoutExpired:
            log.warning("%s did not stop in %.0f s: killing it", name, timeout)
            p.kill()
            return p.wait()

    def stop_all(self, order: list[str]) -> None:
        for name in order:
            self.stop(name)


def wait_for(
    pred: Callable[[], bool], timeout: float, step: float = 0.1, abort: Callable[[], bool] | None = None
) -> bool:
    deadline = time.monotonic() + timeout
    ev = threading.Event()
    while time.monotonic() < deadline:
        if pred():
            return True
        if abort is not None and abort():
            return False
        ev.wait(step)
    return pred()
