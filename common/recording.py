"""Record bus traffic into MCAP and play it back with the original timing.

One MCAP channel per key expression, message encoding ``msgpack`` (the payload
exactly as it travelled), one schema per medgest message type (read from the
payload's ``_type`` without decoding its arrays). Files are zstd-chunked, so
Foxglove and the ``mcap`` CLI can open them.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

import msgpack
from mcap.reader import make_reader
from mcap.writer import Writer

log = logging.getLogger(__name__)
ENCODING = "msgpack"


class RecordingError(ValueError):
    """A recording that cannot be read, with a one-line reason."""


def message_type(payload: bytes) -> str:
    """The ``_type`` of an encoded medgest message, or "unknown" (cheap: reads the first entry)."""
    try:
        up = msgpack.Unpacker(raw=False, max_buffer_size=len(payload) + 1)
        up.feed(payload)
        n = up.read_map_header()
        for _ in range(min(n, 1)):
            k = up.unpack()
            if k == "_type":
                v = up.unpack()
                return v if isinstance(v, str) else "unknown"
    except Exception:
        pass
    return "unknown"


class McapRecorder:
    """Thread-safe writer: ``add(key, payload, t_ns)`` from any subscriber thread."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._fh: BinaryIO = open(self.path, "wb")
        self._writer = Writer(self._fh)
        self._writer.start(profile="", library="medgest")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._seq: dict[int, int] = {}
        self._lock = threading.Lock()
        self.count = 0
        self._closed = False

    def add(self, key: str, payload: bytes, t_ns: int | None = None) -> None:
        t = time.time_ns() if t_ns is None else t_ns
        with self._lock:
            if self._closed:
                return
            ch = self._channels.get(key)
            if ch is None:
                mtype = message_type(payload)
                sid = self._schemas.get(mtype)
                if sid is None:
                    sid = self._writer.register_schema(name=f"medgest.{mtype}", encoding="", data=b"")
                    self._schemas[mtype] = sid
                ch = self._writer.register_channel(topic=key, message_encoding=ENCODING, schema_id=sid)
                self._channels[key] = ch
            seq = self._seq.get(ch, 0)
            self._seq[ch] = seq + 1
            self._writer.add_message(channel_id=ch, log_time=t, data=payload, publish_time=t, sequence=seq)
            self.count += 1

    def close(self) -> None:
        with self._lock:
            if self._closed:
                return
            self._closed = True
            self._writer.finish()
            self._fh.close()

    def __enter__(self) -> McapRecorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass(frozen=True)
class Recorded:
    key: str
    payload: bytes
    t_ns: int


def read(path: str | Path, keys: Iterable[str] | None = None) -> Iterator[Recorded]:
    """Messages of a recording in log-time order (optionally only some keys)."""
    p = Path(path)
    if not p.is_file():
        raise RecordingError(f"{p}: no such file")
    wanted = set(keys) if keys else None
    try:
        with open(p, "rb") as fh:
            reader = make_reader(fh)
            for _schema, channel, message in reader.iter_messages(log_time_order=True):
                if wanted is None or channel.topic in wanted:
                    yield Recorded(channel.topic, bytes(message.data), message.log_time)
    except RecordingError:
        raise
    except Exception as exc:
        raise RecordingError(f"{p}: not a readable MCAP file ({type(exc).__name__}: {exc})") from None


def replay(
    messages: Iterable[Recorded],
    publish: Callable[[str, bytes], None],
    speed: float = 1.0,
    stop: threading.Event | None = None,
    clock: Callable[[], float] = time.monotonic,
) -> int:
    """Publish ``messages`` keeping their spacing divided by ``speed`` (0 = as fast as possible)."""
    if speed < 0:
        raise ValueError("speed must be >= 0")
    stop = stop or threading.Event()
    n = 0
    t0_rec: int | None = None
    t0_wall = clock()
    for m in messages:
        if t0_rec is None:
            t0_rec = m.t_ns
        if speed > 0:
            due = t0_wall + (m.t_ns - t0_rec) / 1e9 / speed
            delay = due - clock()
            if delay > 0 and stop.wait(delay):
                break
        if stop.is_set():
            break
        publish(m.key, m.payload)
        n += 1
    return n
