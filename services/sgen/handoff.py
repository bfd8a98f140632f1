"""The external-generator hand-off (no zenoh here): request files, and an inbox of
BVH texts that arrive either as files in the hand-off folder or from the bus.

See services/sgen/HANDOFF.md for the protocol a generator follows. In short, for an
utterance ``<id>`` sgen writes ``<dir>/<id>.wav`` (16-bit mono PCM of exactly the
sentence) and ``<dir>/<id>.json`` (``utterance_id, text, duration_s, sample_rate,
t0, t1, robot``), each atomically (temp file + rename); the generator answers with
``<dir>/<id>.bvh`` (also written to a temp name and renamed), or puts the BVH text
on ``medgest/<robot>/sgen/bvh/<id>``.
"""

from __future__ import annotations

import json
import logging
import os
import re
import threading
import time
from collections import OrderedDict
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)

BVH_STREAM = "sgen/bvh"  #: medgest/<robot>/sgen/bvh/<utterance_id>
_SAFE = re.compile(r"[^A-Za-z0-9_.\-]")
MAX_BVH_BYTES = 64 * 1024 * 1024


def file_stem(utterance_id: str) -> str:
    """The file name stem for an utterance id: characters outside A-Z a-z 0-9 _ . -
    become '_' (a leading '.' too, so no hidden or relative names)."""
    stem = _SAFE.sub("_", utterance_id)
    return "_" + stem[1:] if stem.startswith(".") else stem


def inbox_key(robot: str, utterance_id: str) -> str:
    """How the inbox files a BVH that came on the bus: per robot and utterance."""
    return f"{robot}/{utterance_id}"


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def wav_bytes(samples: np.ndarray, sample_rate: int) -> bytes:
    """A 16-bit mono PCM WAV file (stdlib wave, so any generator can read it)."""
    import io
    import wave

    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(int(sample_rate))
        w.writeframes(np.asarray(samples, dtype="<i2").tobytes())
    return buf.getvalue()


def write_request(
    folder: Path, utterance_id: str, text: str, samples: np.ndarray, sample_rate: int, t0: float, t1: float, robot: str
) -> tuple[Path, Path]:
    """Write ``<id>.wav`` then ``<id>.json`` (the json last: its presence means ready)."""
    folder.mkdir(parents=True, exist_ok=True)
    stem = file_stem(utterance_id)
    wav, meta = folder / f"{stem}.wav", folder / f"{stem}.json"
    _atomic_write(wav, wav_bytes(samples, sample_rate))
    req = {
        "utterance_id": utterance_id,
        "text": text,
        "duration_s": round(t1 - t0, 6),
        "sample_rate": int(sample_rate),
        "t0": t0,
        "t1": t1,
        "robot": robot,
        "wav": wav.name,
        "answer": f"{stem}.bvh",
    }
    _atomic_write(meta, json.dumps(req, indent=1).encode())
    return wav, meta


class BVHInbox:
    """BVH texts by utterance id, from the bus (``put``) or the folder (``wait`` polls it)."""

    def __init__(self, folder: Path | None, max_items: int = 64, keep_files: bool = False):
        self.folder = folder
        self.keep_files = keep_files
        self.max_items = max_items
        self._items: OrderedDict[str, tuple[str, str]] = OrderedDict()
        self._cv = threading.Condition()

    def put(self, key: str, text: str, origin: str = "bus") -> None:
        """File a BVH under ``key`` (inbox_key(robot, utterance_id))."""
        with self._cv:
            self._items[key] = (text, origin)
            while len(self._items) > self.max_items:
                dropped, _ = self._items.popitem(last=False)
                log.warning("BVH inbox full: dropped the BVH of %s", dropped)
            self._cv.notify_all()

    def _from_folder(self, utterance_id: str) -> tuple[str, str] | None:
        if self.folder is None:
            return None
        path = self.folder / f"{file_stem(utterance_id)}.bvh"
        if not path.is_file():
            return None
        try:
            if path.stat().st_size > MAX_BVH_BYTES:
                raise OSError(f"larger than {MAX_BVH_BYTES} bytes")
            text = path.read_text(errors="replace")
        except OSError as exc:
            log.warning("cannot read %s: %s", path, exc)
            return None
        return text, str(path)

    def wait(
        self,
        utterance_id: str,
        timeout: float,
        poll_s: float = 0.05,
        stop: threading.Event | None = None,
        robot: str = "pepper1",
    ) -> tuple[str, str] | None:
        """(BVH text, origin) once it is there (bus: under inbox_key(robot, id); folder:
        <id>.bvh), or None after ``timeout`` s."""
        deadline = time.monotonic() + timeout
        key = inbox_key(robot, utterance_id)
        while True:
            with self._cv:
                if key in self._items:
                    return self._items.pop(key)
            found = self._from_folder(utterance_id)
            if found is not None:
                return found
            left = deadline - time.monotonic()
            if left <= 0 or (stop is not None and stop.is_set()):
                return None
            with self._cv:
                self._cv.wait_for(lambda: key in self._items, min(poll_s, left))

    def clean(self, utterance_id: str) -> None:
        """Remove this utterance's request and answer files (unless keep_files)."""
        if self.folder is None or self.keep_files:
            return
        stem = file_stem(utterance_id)
        for ext in (".json", ".wav", ".bvh"):
            try:
                (self.folder / f"{stem}{ext}").unlink()
            except FileNotFoundError:
                pass
            except OSError as exc:
                log.warning("cannot remove %s%s: %s", stem, ext, exc)
