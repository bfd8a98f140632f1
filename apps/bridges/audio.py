"""The audio bridge for files and microphones (``medgest bridge audio FILE | --mic``):
AudioChunks onto the bus.

``publish_file``: decode a file (services.asr.audio.load_file), cut it into
``chunk_ms`` blocks of int16 16 kHz and publish each as an AudioChunk
(``source="file"``) with ``t0 = start_epoch + offset``; in real time a block goes out
when its last sample would have been captured, so the camera publisher can be started
on the same clock with the same ``--start-at``. ``tail_silence_s`` of zeros is
appended so the last sentence ends on its own. ``publish_mic``: the same from a
sounddevice input stream (optional dependency, ``pip install medgest[mic]``).

Both send through an ``AudioOutbox`` watched by ``AsrWatch`` (common.outbox):
audio said while ASR restarts is held (the last ``keep_s`` seconds) and re-sent when
ASR is back; what an outage longer than that loses is logged and counted.
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from common import keys
from common.bus import Bus, has_subscribers
from common.messages import AudioChunk
from common.outbox import AsrWatch, AudioOutbox, outbox_for
from services.asr.audio import RATE, load_file, to_int16

log = logging.getLogger(__name__)


class MicUnavailable(RuntimeError):
    """No sounddevice or no input device; one line."""


def file_blocks(x: np.ndarray, chunk_ms: int = 100, tail_silence_s: float = 0.0) -> Iterator[tuple[int, np.ndarray]]:
    """(sample offset, int16 block) pairs covering ``x`` then ``tail_silence_s`` of zeros."""
    step = max(1, int(RATE * chunk_ms / 1000))
    pcm = to_int16(x)
    if tail_silence_s > 0:
        pcm = np.concatenate([pcm, np.zeros(int(tail_silence_s * RATE), np.int16)])
    for i in range(0, len(pcm), step):
        yield i, pcm[i : i + step]


def wait_for_subscriber(bus: Bus, robot: str, timeout_s: float, stop: threading.Event) -> bool:
    """Block until something subscribes to the robot's audio key (or ``timeout_s``)."""
    if timeout_s <= 0:
        return True
    pub = bus.session.declare_publisher(keys.key(robot, keys.AUDIO))
    try:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and not stop.is_set():
            if has_subscribers(pub):
                return True
            stop.wait(0.02)
        return False
    finally:
        pub.undeclare()


def publish_file(
    bus: Bus,
    path: str | Path,
    robot: str,
    start_at: float | None = None,
    realtime: bool = True,
    chunk_ms: int = 100,
    tail_silence_s: float = 0.0,
    stop: threading.Event | None = None,
    wait_s: float = 5.0,
    samples: np.ndarray | None = None,
    outbox: AudioOutbox | None = None,
) -> dict:
    """Publish a file's audio (``samples``: already decoded by load_file) through
    ``outbox`` (default: one watching ASR, holding 30 s); returns
    {"chunks", "duration_s", "start", "end", "outbox": its counters}."""
    stop = stop or threading.Event()
    box = outbox or outbox_for(bus)
    with AsrWatch(bus, robot, box):
        r = _publish_file(bus, path, robot, start_at, realtime, chunk_ms, tail_silence_s, stop, wait_s, samples, box)
    return {**r, "outbox": box.stats()}


def _publish_file(
    bus: Bus,
    path: str | Path,
    robot: str,
    start_at: float | None,
    realtime: bool,
    chunk_ms: int,
    tail_silence_s: float,
    stop: threading.Event,
    wait_s: float,
    samples: np.ndarray | None,
    outbox: AudioOutbox,
) -> dict:
    x = load_file(path) if samples is None else samples  # AudioFileError before anything is published
    if not wait_for_subscriber(bus, robot, wait_s, stop):
        log.warning("no subscriber for %s after %.1f s; publishing anyway", keys.key(robot, keys.AUDIO), wait_s)
    start = time.time() if start_at is None else float(start_at)
    if realtime and start > time.time():
        log.info("waiting %.2f s for the start time", start - time.time())
        stop.wait(start - time.time())
    n = 0
    for seq, (offset, block) in enumerate(file_blocks(x, chunk_ms, tail_silence_s)):
        if stop.is_set():
            break
        t0 = start + offset / RATE
        if realtime:
            due = t0 + len(block) / RATE
            delay = due - time.time()
            if delay > 0 and stop.wait(delay):
                break
        outbox.put(AudioChunk(robot=robot, seq=seq, t0=t0, sample_rate=RATE, samples=block, source="file"))
        n += 1
    duration = len(x) / RATE
    log.info("published %d chunks (%.2f s of audio) from %s", n, duration, path)
    return {"chunks": n, "duration_s": round(duration, 3), "start": start, "end": start + duration + tail_silence_s}


def check_mic(device: str | int | None = None):
    """The sounddevice module, once it is known that ``device`` (default: the system's
    input) records 16 kHz mono int16; MicUnavailable (one line) otherwise."""
    try:
        import sounddevice as sd
    except (ImportError, OSError) as exc:
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MicUnavailable(
            f"no microphone support: sounddevice is not usable ({detail}); "
            "pip install 'medgest[mic]' and the PortAudio library"
        ) from None
    try:
        sd.check_input_settings(device=device, channels=1, samplerate=RATE, dtype="int16")
    except Exception as exc:
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise MicUnavailable(f"no usable microphone{f' {device!r}' if device is not None else ''}: {detail}") from None
    return sd


def publish_mic(
    bus: Bus,
    robot: str,
    chunk_ms: int = 100,
    stop: threading.Event | None = None,
    device: str | int | None = None,
    duration_s: float | None = None,
    outbox: AudioOutbox | None = None,
) -> int:
    """Publish the default (or named) microphone until ``stop`` or ``duration_s``,
    through ``outbox`` (default: one watching ASR, holding 30 s)."""
    stop = stop or threading.Event()
    sd = check_mic(device)
    box = outbox or outbox_for(bus)
    blocks: queue.Queue[tuple[float, np.ndarray]] = queue.Queue(maxsize=1000)
    block = max(1, int(RATE * chunk_ms / 1000))

    def callback(indata, frames, _time_info, status) -> None:  # PortAudio thread
        if status:
            log.warning("microphone: %s", status)
        try:
            blocks.put_nowait((time.time() - frames / RATE, indata[:, 0].copy()))
        except queue.Full:
            log.warning("microphone block dropped: publisher too slow")

    n = 0
    started = time.monotonic()
    with (
        AsrWatch(bus, robot, box),
        sd.InputStream(samplerate=RATE, channels=1, dtype="int16", blocksize=block, device=device, callback=callback),
    ):
        log.info("publishing the microphone on %s", keys.key(robot, keys.AUDIO))
        while not stop.is_set():
            if duration_s is not None and time.monotonic() - started > duration_s:
                break
            try:
                t0, samples = blocks.get(timeout=0.1)
            except queue.Empty:
                continue
            box.put(AudioChunk(robot=robot, seq=n, t0=t0, sample_rate=RATE, samples=samples, source="mic"))
            n += 1
    return n
