"""The rating page's core, without HTTP: whose turn it is, what an answer must be, and the
answers file (one CSV row appended, flushed and fsync'd per answer, so nothing already
given is lost if the browser or the server closes). Reading the file back tells where
each participant stopped, so a reopened page carries on from there.
"""

from __future__ import annotations

import csv
import json
import logging
import os
import threading
import time
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)
FIELDS = ("time", "participant", "block", "question", "trial", "clip", "rating")


class AnswerError(ValueError):
    """An answer the study cannot take (one line naming what is wrong)."""


def read_rows(path: Path) -> tuple[list[dict[str, str]], list[str]]:
    """(rows, problems): the answers file's well-formed rows and one line per malformed one."""
    if not path.is_file():
        return [], []
    rows, problems = [], []
    with path.open(newline="") as fh:
        for n, row in enumerate(csv.DictReader(fh), start=2):
            if None in row or any(row.get(f) in (None, "") for f in FIELDS):
                problems.append(f"{path.name} line {n}: malformed row {list(row.values())}")
                continue
            try:
                int(row["block"]), int(row["trial"]), int(row["rating"])
            except ValueError:
                problems.append(f"{path.name} line {n}: block, trial and rating must be integers")
                continue
            rows.append(row)
    return rows, problems


class Study:
    """One participant at a time: ``active`` is the one named, else the first with
    trials left; an answer for anyone else is refused."""

    def __init__(self, root: Path, participant: str | None = None):
        self.root = root
        meta = json.loads((root / "study.json").read_text())
        self.questions: dict[str, Any] = meta["questions"]
        self.scale = tuple(meta["scale"])
        self.playlists: dict[str, dict] = {}
        for p in sorted((root / "playlists").glob("*.json")):
            pl = json.loads(p.read_text())
            self.playlists[pl["participant"]] = pl
        if not self.playlists:
            raise AnswerError(f"{root}/playlists has no participant: run medgest study make first")
        if participant is not None and participant not in self.playlists:
            raise AnswerError(f"unknown participant {participant!r}; known: {', '.join(self.playlists)}")
        self.only = participant
        self.path = root / "answers.csv"
        self._lock = threading.Lock()
        self.answered: dict[str, set[tuple[int, int]]] = {p: set() for p in self.playlists}
        rows, problems = read_rows(self.path)
        for msg in problems:
            log.warning("%s", msg)
        for r in rows:
            if r["participant"] in self.answered:
                self.answered[r["participant"]].add((int(r["block"]), int(r["trial"])))

    def _total(self, pid: str) -> int:
        return sum(len(b["trials"]) for b in self.playlists[pid]["blocks"])

    def done(self, pid: str) -> bool:
        return len(self.answered[pid]) >= self._total(pid)

    @property
    def active(self) -> str | None:
        if self.only is not None:
            return None if self.done(self.only) else self.only
        return next((p for p in self.playlists if not self.done(p)), None)

    def session(self) -> dict[str, Any]:
        """What the page needs: the active participant's blocks and what is answered already."""
        with self._lock:
            pid = self.active
            if pid is None:
                return {"done": True}
            blocks = [
                {
                    "question": b["question"],
                    "text": self.questions[b["question"]]["text"],
                    "low": self.questions[b["question"]]["low"],
                    "high": self.questions[b["question"]]["high"],
                    "sound": self.questions[b["question"]]["version"] == "speech",
                    "trials": b["trials"],
                }
                for b in self.playlists[pid]["blocks"]
            ]
            return {
                "participant": pid,
                "scale": list(self.scale),
                "blocks": blocks,
                "answered": sorted([b, t] for b, t in self.answered[pid]),
            }

    def answer(self, data: Any) -> dict[str, Any]:
        """Check one answer and append it; AnswerError (one line) when it cannot be taken."""
        if not isinstance(data, dict):
            raise AnswerError("an answer is a JSON object {participant, block, trial, clip, rating}")
        missing = [k for k in ("participant", "block", "trial", "clip", "rating") if k not in data]
        if missing:
            raise AnswerError(f"answer without {', '.join(missing)}")
        pid = data["participant"]
        with self._lock:
            if pid != self.active:
                raise AnswerError(f"participant {pid!r} is not the one rating now ({self.active})")
            blocks = self.playlists[pid]["blocks"]
            b, t, rating = data["block"], data["trial"], data["rating"]
            if not (type(b) is int and 0 <= b < len(blocks)):
                raise AnswerError(f"participant {pid}: no block {b!r}")
            trials = blocks[b]["trials"]
            if not (type(t) is int and 0 <= t < len(trials)):
                raise AnswerError(f"participant {pid} block {b}: no trial {t!r}")
            if data["clip"] != trials[t]:
                raise AnswerError(f"participant {pid} block {b} trial {t}: clip {data['clip']!r} is not that trial's")
            lo, hi = self.scale
            if not (type(rating) is int and lo <= rating <= hi):
                raise AnswerError(
                    f"participant {pid} block {b} trial {t}: rating {rating!r} is not an integer {lo}-{hi}"
                )
            if (b, t) in self.answered[pid]:
                raise AnswerError(f"participant {pid} block {b} trial {t}: already answered")
            row = {
                "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                "participant": pid,
                "block": b,
                "question": blocks[b]["question"],
                "trial": t,
                "clip": trials[t],
                "rating": rating,
            }
            self._append(row)
            self.answered[pid].add((b, t))
            return {"ok": True, "left": self._total(pid) - len(self.answered[pid])}

    def _append(self, row: dict[str, Any]) -> None:
        new = not self.path.exists() or self.path.stat().st_size == 0
        with self.path.open("a", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=FIELDS)
            if new:
                w.writeheader()
            w.writerow(row)
            fh.flush()
            os.fsync(fh.fileno())
