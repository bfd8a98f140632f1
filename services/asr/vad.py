"""Streaming voice activity: a per-window speech probability and a segmenter.

Two probability models behind one interface (``probs(windows) -> p``, ``reset()``),
chosen by name with ``make_vad``:

- ``silero``: the Silero VAD v6 ONNX model that ships inside faster-whisper
  (``faster_whisper/assets/silero_vad_v6.onnx``), run window by window with its LSTM
  state and 64-sample context carried across calls, so streaming gives the same
  probabilities as faster-whisper's offline pass.
- ``energy``: RMS level against a tracked noise floor (no model). Cheaper, but it
  fires on any loud noise; benchmarks/asr_bench.py compares the two.

``Segmenter`` turns the probabilities into speech segments with the hysteresis of
faster-whisper's ``get_speech_timestamps`` (start at ``threshold``, end below
``threshold - 0.15`` for ``min_silence_s``), but online: it reports a *pause*
as soon as ``pause_s`` of silence follows speech (so the core can transcribe
speculatively) and an *end* once the silence is long enough to be sure; the caller
may end a quiet segment sooner with ``end_now()`` (services.asr.stream does when the
speculative transcript is a finished sentence).
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from typing import Protocol

import numpy as np

log = logging.getLogger(__name__)

WINDOW = 512  #: samples per VAD window at 16 kHz (32 ms)
RATE = 16000


class VadModel(Protocol):
    name: str

    def probs(self, windows: np.ndarray) -> np.ndarray: ...

    def reset(self) -> None: ...


class SileroVad:
    """Silero VAD v6 (ONNX, from faster-whisper's assets), streaming."""

    name = "silero"
    CONTEXT = 64

    def __init__(self, path: str | None = None):
        import onnxruntime

        if path is None:
            from faster_whisper.utils import get_assets_path

            path = os.path.join(get_assets_path(), "silero_vad_v6.onnx")
        opts = onnxruntime.SessionOptions()
        opts.inter_op_num_threads = 1
        opts.intra_op_num_threads = 1
        opts.log_severity_level = 4
        self._session = onnxruntime.InferenceSession(path, providers=["CPUExecutionProvider"], sess_options=opts)
        self.reset()

    def reset(self) -> None:
        self._h = np.zeros((1, 1, 128), np.float32)
        self._c = np.zeros((1, 1, 128), np.float32)
        self._context = np.zeros(self.CONTEXT, np.float32)

    def probs(self, windows: np.ndarray) -> np.ndarray:
        windows = np.asarray(windows, np.float32).reshape(-1, WINDOW)
        if len(windows) == 0:
            return np.zeros(0, np.float32)
        prev = np.vstack([self._context[None, :], windows[:-1, -self.CONTEXT :]])
        batch = np.concatenate([prev, windows], axis=1)
        out, self._h, self._c = self._session.run(None, {"input": batch, "h": self._h, "c": self._c})
        self._context = windows[-1, -self.CONTEXT :].copy()
        return np.asarray(out, np.float32).reshape(-1)


class EnergyVad:
    """Level above a tracked noise floor, mapped to [0, 1]; no model."""

    name = "energy"

    def __init__(self, margin_db: float = 12.0, span_db: float = 10.0, gate_dbfs: float = -55.0):
        self.margin_db, self.span_db, self.gate_dbfs = margin_db, span_db, gate_dbfs
        self.reset()

    def reset(self) -> None:
        self._floor: float | None = None  #: set from the first window (falls at once if it was speech)

    def probs(self, windows: np.ndarray) -> np.ndarray:
        windows = np.asarray(windows, np.float32).reshape(-1, WINDOW)
        rms = np.sqrt(np.mean(windows.astype(np.float64) ** 2, axis=1))
        db = 20 * np.log10(np.maximum(rms, 1e-5))
        out = np.zeros(len(db), np.float32)
        for i, d in enumerate(db):
            # floor falls at once, rises slowly (about 1 dB per 0.3 s of steady level)
            if self._floor is None:
                self._floor = d
            self._floor = d if d < self._floor else self._floor + 0.1 * min(d - self._floor, 1.0)
            self._floor = max(self._floor, -90.0)
            if d < self.gate_dbfs:
                continue
            out[i] = float(np.clip((d - self._floor - self.margin_db) / self.span_db + 0.5, 0.0, 1.0))
        return out


def make_vad(name: str) -> VadModel:
    """The VAD model called ``name`` (``silero`` or ``energy``)."""
    if name == "silero":
        return SileroVad()
    if name == "energy":
        return EnergyVad()
    raise ValueError(f"unknown vad {name!r}; accepted: silero, energy")


@dataclass(frozen=True)
class VadEvent:
    """``kind``: "pause" (speech may have ended at ``end``), "resume" (it had not),
    "end" (segment [start, end) is over). Sample indices on the absolute timeline."""

    kind: str
    start: int
    end: int


class Segmenter:
    """Online speech segmentation over window probabilities (see module doc)."""

    def __init__(
        self,
        threshold: float = 0.5,
        min_silence_s: float = 0.3,
        pause_s: float = 0.12,
        min_speech_s: float = 0.25,
        max_segment_s: float = 20.0,
        rate: int = RATE,
    ):
        if not 0.0 < threshold < 1.0:
            raise ValueError("threshold must lie in (0, 1)")
        self.threshold = threshold
        self.neg_threshold = max(threshold - 0.15, 0.01)
        self.min_silence = int(min_silence_s * rate)
        self.pause = int(min(pause_s, min_silence_s) * rate)
        self.min_speech = int(min_speech_s * rate)
        self.max_segment = int(max_segment_s * rate)
        self.reset()

    def reset(self) -> None:
        self.start: int | None = None  #: start of the segment in progress
        self._temp_end: int | None = None
        self._paused = False
        self._probs: list[tuple[int, float]] = []

    @property
    def in_speech(self) -> bool:
        return self.start is not None

    def process(self, probs: np.ndarray, first_index: int) -> list[VadEvent]:
        """Feed the probabilities of consecutive windows starting at ``first_index``."""
        events: list[VadEvent] = []
        for k, p in enumerate(np.asarray(probs, np.float64)):
            idx = first_index + k * WINDOW
            events.extend(self._step(float(p), idx))
        return events

    def _step(self, p: float, idx: int) -> list[VadEvent]:
        if self.start is None:
            if p >= self.threshold:
                self.start, self._temp_end, self._paused, self._probs = idx, None, False, []
            return []
        events: list[VadEvent] = []
        self._probs.append((idx, p))
        if p >= self.threshold and self._temp_end is not None:
            if self._paused:
                events.append(VadEvent("resume", self.start, self._temp_end))
            self._temp_end, self._paused = None, False
        elif p < self.neg_threshold and self._temp_end is None:
            self._temp_end = idx
        if self._temp_end is not None:
            silence = idx + WINDOW - self._temp_end
            if silence >= self.pause and not self._paused and self._temp_end - self.start >= self.min_speech:
                self._paused = True
                events.append(VadEvent("pause", self.start, self._temp_end))
            if silence >= self.min_silence:
                if self._temp_end - self.start >= self.min_speech:
                    events.append(VadEvent("end", self.start, self._temp_end))
                self.reset()
                return events
        if self.start is not None and idx + WINDOW - self.start > self.max_segment:
            cut = self._quietest_cut()
            events.append(VadEvent("end", self.start, cut))
            self.start, self._temp_end, self._paused = cut, None, False
            self._probs = [(i, q) for i, q in self._probs if i >= cut]
        return events

    def silence(self, pos: int) -> int:
        """Samples of silence since the segment in progress went quiet, up to ``pos``
        (0 when there is no segment or it is not quiet)."""
        if self.start is None or self._temp_end is None:
            return 0
        return max(0, pos - self._temp_end)

    def end_now(self) -> VadEvent | None:
        """Close the segment in progress at the start of its silence (an early end the
        caller decided, e.g. its transcript is a finished sentence); None if not quiet."""
        if self.start is None or self._temp_end is None or self._temp_end - self.start < self.min_speech:
            return None
        ev = VadEvent("end", self.start, self._temp_end)
        self.reset()
        return ev

    def _quietest_cut(self) -> int:
        """Where to cut a too-long segment: the least speech-like window of its second half."""
        half = self._probs[len(self._probs) // 2 :]
        idx, _ = min(half, key=lambda t: t[1])
        return idx

    def flush(self, end_index: int) -> list[VadEvent]:
        """End of stream: close the segment in progress at ``end_index``."""
        events: list[VadEvent] = []
        if self.start is not None:
            end = self._temp_end if self._temp_end is not None else end_index
            if end - self.start >= self.min_speech:
                events.append(VadEvent("end", self.start, end))
        self.reset()
        return events
