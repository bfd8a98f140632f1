"""Real service processes on loopback, fed from the committed recordings."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from common.bus import Bus, TransportConfig
from common.presence import alive_services
from common.recording import read, replay
from tests.conftest import free_port

REPO = Path(__file__).resolve().parents[2]
RECORDINGS = REPO / "tests" / "recordings"


class Harness:
    """A listening test bus plus service processes that connect to it."""

    def __init__(self, tmp: Path):
        self.endpoint = f"tcp/127.0.0.1:{free_port()}"
        self.tmp = tmp
        self.bus = Bus(TransportConfig(listen=[self.endpoint]), "harness")
        self.procs: list[subprocess.Popen] = []

    def start(self, service: str, *extra: str, timeout: float = 60.0) -> subprocess.Popen:
        log = open(self.tmp / f"{service}.log", "wb")
        proc = subprocess.Popen(
            [
                sys.executable,
                "-m",
                f"services.{service}",
                "--connect",
                self.endpoint,
                "--listen",
                f"tcp/127.0.0.1:{free_port()}",
                "--robot",
                "pepper1",
                *extra,
            ],
            stdout=log,
            stderr=subprocess.STDOUT,
            cwd=REPO,
            env=dict(os.environ, PYTHONUNBUFFERED="1"),
        )
        self.procs.append(proc)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if proc.poll() is not None:
                raise AssertionError(f"{service} exited {proc.returncode}: {self.log(service)[-2000:]}")
            if service in alive_services(self.bus, 0.5).get("pepper1", {}):
                return proc
        raise AssertionError(f"{service} did not come up: {self.log(service)[-2000:]}")

    def log(self, service: str) -> str:
        return (self.tmp / f"{service}.log").read_text(errors="replace")

    def replay(self, name: str, keys: list[str] | None = None, speed: float = 0.0) -> int:
        msgs = list(read(RECORDINGS / name, keys))
        return replay(msgs, self.bus.publish_raw, speed)

    def close(self) -> None:
        for p in self.procs:
            if p.poll() is None:
                p.terminate()
        for p in self.procs:
            try:
                p.wait(15)
            except subprocess.TimeoutExpired:
                p.kill()
        self.bus.close()


@pytest.fixture
def harness(tmp_path: Path) -> Iterator[Harness]:
    h = Harness(tmp_path)
    with h.bus:
        try:
            yield h
        finally:
            h.close()
