"""The rig of the kill -9 tests (tests/*/test_restart.py): services as real processes,
clients of one endpoint for robot pepper1 with a log file each, stopped with SIGTERM and
then SIGKILL, and the tails of their logs for a failed wait's message."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

from apps.demo.procs import wait_for

REPO = Path(__file__).resolve().parents[1]


def start(name: str, endpoint: str, log: Path, sets: Sequence[str] = ()) -> subprocess.Popen:
    """``python -m services.<name>`` with ``--set`` for each of ``sets`` (FIELD=VALUE)."""
    argv = [sys.executable, "-m", f"services.{name}", "--mode", "client", "--connect", endpoint, "--robot", "pepper1"]
    for s in sets:
        argv += ["--set", s]
    with log.open("wb") as fh:
        return subprocess.Popen(argv, stdout=fh, stderr=subprocess.STDOUT, cwd=REPO, env=dict(os.environ))


def motion_sets(work: Path, *more: str) -> list[str]:
    """An arbiter that moves at once, plays into ``work``/rec.jsonl and journals into ``work``."""
    return ["auto_activate=true", "backend=record", f"record_path={work / 'rec.jsonl'}", f"journal_dir={work}", *more]


def stop(procs: Iterable[subprocess.Popen]) -> None:
    """SIGTERM each still running, last started first; SIGKILL after 10 s."""
    for p in reversed(list(procs)):
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(10)


def tails(work: Path, n: int = 12) -> str:
    """The last ``n`` lines of each log in ``work``."""
    out = []
    for log in sorted(work.glob("*.log")):
        lines = log.read_text(errors="replace").splitlines()[-n:]
        out.append(f"--- {log.name}\n" + "\n".join(lines))
    return "\n".join(out)


def wait(pred: Callable[[], bool], timeout: float) -> bool:
    return wait_for(pred, timeout, step=0.05)
