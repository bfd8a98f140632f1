"""Offline transcription of a file through the *streaming* core (tested code = served code).

The file is decoded to 16 kHz and fed to ``StreamingASR`` in chunks of ``chunk_ms``
with t0 = offset in seconds (plus ``start``), exactly as the service would see it
from the bus, then flushed. Speculation is off (there is no latency to hide) and a sentence that ends
in "." waits for a lower-case continuation (``confirm_s``, see services.asr.stream).
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np

from services.asr.audio import load_file
from services.asr.config import Settings
from services.asr.stream import HeardSentence, StreamingASR
from services.asr.transcriber import WhisperTranscriber
from services.asr.vad import make_vad

log = logging.getLogger(__name__)
RATE = 16000


def build_core(
    settings: Settings, speculate: bool | None = None, transcriber: WhisperTranscriber | None = None
) -> StreamingASR:
    tr = transcriber or WhisperTranscriber(**settings.transcriber_kwargs())
    return StreamingASR(tr, make_vad(settings.vad), settings.stream_options(speculate))


def run_samples(core: StreamingASR, x: np.ndarray, chunk_ms: int = 100, start: float = 0.0) -> list[HeardSentence]:
    """Feed ``x`` (float32 16 kHz) through ``core`` chunk by chunk, then flush."""
    step = max(1, int(RATE * chunk_ms / 1000))
    out: list[HeardSentence] = []
    for i in range(0, len(x), step):
        out += core.feed(x[i : i + step], start + i / RATE)
    out += core.flush()
    return out


OFFLINE_CONFIRM_S = 2.0
#: offline there is no latency to keep: Whisper's full 30 s window (its casing of a
#: continuation after a pause, which confirm_s relies on, is better with it)
OFFLINE_WINDOW_S = 0.0


def transcribe_file(
    path: str | Path, settings: Settings, chunk_ms: int = 100, transcriber: WhisperTranscriber | None = None
) -> dict:
    """``{"sentences": [...], "model", "rtf", ...}`` for one file (AudioFileError if unreadable).

    Unless ``settings.confirm_s`` is set, sentences ending in "." wait up to
    OFFLINE_CONFIRM_S for a lower-case continuation, and unless ``settings.window_s`` is
    set explicitly Whisper gets its full 30 s window (no latency to keep here). A given
    ``transcriber`` is used as it is."""
    if settings.confirm_s == 0:
        settings = settings.model_copy(update={"confirm_s": OFFLINE_CONFIRM_S})
    if "window_s" not in settings.model_fields_set:
        settings = settings.model_copy(update={"window_s": OFFLINE_WINDOW_S})
    x = load_file(path)
    core = build_core(settings, speculate=False, transcriber=transcriber)
    try:
        t_start = time.perf_counter()
        sentences = run_samples(core, x, chunk_ms)
        wall = time.perf_counter() - t_start
    finally:
        core.close()
    duration = len(x) / RATE
    return {
        "file": str(path),
        "duration_s": round(duration, 3),
        "model": core.tr.model_name,
        "vad": settings.vad,
        "rtf": round(wall / duration, 4) if duration else 0.0,
        "wall_s": round(wall, 3),
        "segments": core.stats.segments,
        "options": settings.model_dump(),
        "sentences": [
            {
                "text": s.text,
                "t0": round(s.t0, 3),
                "t1": round(s.t1, 3),
                "confidence": round(s.confidence, 3),
                "language": s.language,
            }
            for s in sentences
        ],
    }
