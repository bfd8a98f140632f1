"""The utterances an arbiter has ended, so each gets exactly one outcome even across a
restart: a message re-delivered from the bus's history after a crash is recognised and
ignored instead of being performed again.

``Ended`` keeps the ids in memory (bounded); ``Journal`` also appends each id to a file,
reads it back at start and rewrites it, newest ids only, when it grows past twice its
bound. The control loop only writes and flushes (a kill -9 keeps what was flushed);
``sync()``, called by the arbiter's publisher before an outcome goes out, fsyncs, so the
50 Hz loop never waits on the disk and no outcome is out before its id is on it.

A gesture that starts playing is marked too (a line of a tab and its id): one started
but never ended was cut short by a crash, and ``interrupted()`` names it after the
restart, so the arbiter answers it once and does not play it again from history.
So is when each utterance was first heard (two tabs, the wall time, a tab, the id):
after a restart its gesture's lateness still counts from then, on this host's clock."""

from __future__ import annotations

import logging
import os
import threading
from collections import OrderedDict
from pathlib import Path

log = logging.getLogger(__name__)


class Ended:
    """The newest ``keep`` utterance ids that have an outcome."""

    def __init__(self, keep: int = 10_000):
        if keep < 1:
            raise ValueError("keep must be >= 1")
        self.keep = keep
        self._ids: OrderedDict[str, None] = OrderedDict()
        self._started: OrderedDict[str, None] = OrderedDict()  #: started, not yet ended
        self._heard: OrderedDict[str, float] = OrderedDict()  #: first heard (unix s), not yet ended

    def __contains__(self, uid: object) -> bool:
        return uid in self._ids

    def __len__(self) -> int:
        return len(self._ids)

    def _remember(self, uid: str) -> None:
        self._ids[uid] = None
        self._ids.move_to_end(uid)
        while len(self._ids) > self.keep:
            self._ids.popitem(last=False)

    def add(self, uid: str) -> None:
        self._remember(uid)
        self._started.pop(uid, None)
        self._heard.pop(uid, None)

    def hear(self, uid: str, wall: float) -> None:
        """``uid`` was first heard at ``wall`` (unix s; the earliest time told is kept)."""
        self._heard[uid] = min(wall, self._heard.get(uid, wall))
        while len(self._heard) > self.keep:
            self._heard.popitem(last=False)

    def heard_times(self) -> dict[str, float]:
        """When each utterance not yet ended was first heard (unix s)."""
        return {u: t for u, t in self._heard.items() if u not in self._ids}

    def start(self, uid: str) -> None:
        """``uid``'s gesture starts playing."""
        self._started[uid] = None
        while len(self._started) > self.keep:
            self._started.popitem(last=False)

    def interrupted(self) -> list[str]:
        """Started and never ended (by a previous run, for a Journal), oldest first."""
        return [u for u in self._started if u not in self._ids]

    def sync(self) -> None:
        """Make what was recorded durable (nothing to do in memory)."""


def _clean(uid: str) -> str:
    return uid.replace("\n", " ").replace("\t", " ")


class Journal(Ended):
    """``Ended`` backed by a file of one id per line."""

    def __init__(self, path: str | Path, keep: int = 10_000):
        super().__init__(keep)
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        lines = 0
        if self.path.exists():
            with self.path.open(encoding="utf-8", errors="replace") as f:
                for line in f:
                    uid = line.rstrip("\n")
                    if uid.startswith("\t\t"):
                        wall, _, uid = uid[2:].partition("\t")
                        try:
                            Ended.hear(self, uid, float(wall))
                        except ValueError:
                            log.warning("journal %s: unreadable line %r skipped", self.path, line[:80])
                    elif uid.startswith("\t"):
                        Ended.start(self, uid[1:])
                    elif uid:
                        Ended.add(self, uid)
                    lines += 1
        self._lines = lines
        self._io = threading.Lock()  #: the file, between the control loop and sync()
        self._unsynced = False
        self._file = self.path.open("a", encoding="utf-8")
        log.info(
            "journal %s: %d ended utterance(s) remembered, %d cut short",
            self.path,
            len(self),
            len(self.interrupted()),
        )

    def add(self, uid: str) -> None:
        uid = _clean(uid)
        super().add(uid)
        self._append(uid)

    def start(self, uid: str) -> None:
        uid = _clean(uid)
        super().start(uid)
        self._append("\t" + uid)

    def hear(self, uid: str, wall: float) -> None:
        uid = _clean(uid)
        if uid in self._heard and self._heard[uid] <= wall:
            return
        super().hear(uid, wall)
        self._append(f"\t\t{wall:.3f}\t{uid}")

    def _append(self, line: str) -> None:
        with self._io:
            self._file.write(line + "\n")
            self._file.flush()
            self._unsynced = True
            self._lines += 1
            if self._lines > 2 * self.keep:
                self._compact()

    def sync(self) -> None:
        """fsync what the control loop wrote since the last call (no-op when nothing)."""
        with self._io:
            if self._unsynced:
                os.fsync(self._file.fileno())
                self._unsynced = False

    def _compact(self) -> None:
        tmp = self.path.with_name(self.path.name + ".tmp")
        with tmp.open("w", encoding="utf-8") as f:
            f.writelines(uid + "\n" for uid in self._ids)
            f.writelines("\t" + uid + "\n" for uid in self.interrupted())
            f.writelines(f"\t\t{t:.3f}\t{uid}\n" for uid, t in self.heard_times().items())
            f.flush()
            os.fsync(f.fileno())
        self._file.close()
        tmp.replace(self.path)
        self._file = self.path.open("a", encoding="utf-8")
        self._lines = len(self._ids) + len(self.interrupted()) + len(self.heard_times())
        self._unsynced = False

    def close(self) -> None:
        self.sync()
        with self._io:
            self._file.close()


def state_dir() -> Path:
    """Where services keep state across restarts: ``$MEDGEST_STATE_DIR``, else
    ``~/.local/state/medgest``."""
    env = os.environ.get("MEDGEST_STATE_DIR")
    return Path(env) if env else Path.home() / ".local" / "state" / "medgest"
