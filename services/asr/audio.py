"""Audio helpers (pure): decode files, resample streams to 16 kHz, vet chunks.

- ``load_file(path)``: wav / flac / ogg through soundfile, anything else (mp3, a
  video's audio track) through PyAV (FFmpeg); mono float32 at 16 kHz. Raises
  ``AudioFileError`` with a one-line reason for a missing, empty or corrupt file.
- ``StreamResampler``: a per-stream polyphase resampler that keeps its filter
  state across chunks, so a 48 kHz microphone gives the same samples chunked or not
  (it restarts when the rate changes).
- ``check_chunk``: why a chunk must be rejected (clipping), or None. NaN / inf float
  chunks never get here: common.messages rejects them at decode time.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path
from typing import Any

import numpy as np

log = logging.getLogger(__name__)
RATE = 16000
_SOUNDFILE_EXT = {".wav", ".flac", ".ogg", ".oga", ".aif", ".aiff"}


class AudioFileError(ValueError):
    """A file that cannot be read as audio; one line."""


def to_float(samples: np.ndarray) -> np.ndarray:
    if samples.dtype == np.int16:
        return samples.astype(np.float32) / 32768.0
    return np.asarray(samples, np.float32)


def to_int16(samples: np.ndarray) -> np.ndarray:
    return (np.clip(samples, -1.0, 32767 / 32768) * 32768.0).round().astype(np.int16)


def resample(x: np.ndarray, rate_in: int, rate_out: int = RATE) -> np.ndarray:
    """Whole-signal polyphase resampling (files)."""
    if rate_in == rate_out:
        return np.asarray(x, np.float32)
    from scipy.signal import resample_poly

    g = math.gcd(rate_in, rate_out)
    return resample_poly(x, rate_out // g, rate_in // g).astype(np.float32)


def load_file(path: str | Path) -> np.ndarray:
    """Mono float32 16 kHz samples of ``path`` (an audio file or a video's audio)."""
    p = Path(path)
    if not p.is_file():
        raise AudioFileError(f"{p}: no such file")
    if p.stat().st_size == 0:
        raise AudioFileError(f"{p}: empty file")
    x = None
    if p.suffix.lower() in _SOUNDFILE_EXT:
        try:
            import soundfile as sf

            data, rate = sf.read(str(p), dtype="float32", always_2d=True)
            x = resample(data.mean(axis=1), int(rate))
        except Exception:
            x = None
    if x is None:
        x = _load_av(p)
    if x.size == 0:
        raise AudioFileError(f"{p}: no audio samples")
    if not np.all(np.isfinite(x)):
        raise AudioFileError(f"{p}: audio contains NaN or inf")
    return np.clip(x, -1.0, 1.0).astype(np.float32)


def _load_av(p: Path) -> np.ndarray:
    import av

    try:
        with av.open(str(p)) as container:
            if not container.streams.audio:
                raise AudioFileError(f"{p}: no audio track")
            resampler = av.AudioResampler(format="flt", layout="mono", rate=RATE)
            parts: list[np.ndarray] = []
            for frame in container.decode(audio=0):
                for out in resampler.resample(frame):
                    parts.append(out.to_ndarray().reshape(-1))
            for out in resampler.resample(None):
                parts.append(out.to_ndarray().reshape(-1))
    except AudioFileError:
        raise
    except Exception as exc:
        raise AudioFileError(
            f"{p}: not a readable audio or video file ({type(exc).__name__}: "
            f"{str(exc).splitlines()[0] if str(exc) else 'no detail'})"
        ) from None
    return np.concatenate(parts).astype(np.float32) if parts else np.zeros(0, np.float32)


class StreamResampler:
    """Resample a chunked stream to 16 kHz, keeping filter state across chunks."""

    def __init__(self, rate_out: int = RATE):
        self.rate_out = rate_out
        self._rate_in: int | None = None
        self._resampler: Any = None  #: av.AudioResampler, built for the first chunk at another rate

    def __call__(self, x: np.ndarray, rate_in: int) -> np.ndarray:
        x = np.asarray(x, np.float32)
        if rate_in == self.rate_out:
            self._rate_in, self._resampler = rate_in, None
            return x
        import av

        if rate_in != self._rate_in or self._resampler is None:
            self._rate_in = rate_in
            self._resampler = av.AudioResampler(format="flt", layout="mono", rate=self.rate_out)
        frame = av.AudioFrame.from_ndarray(x.reshape(1, -1), format="flt", layout="mono")
        frame.sample_rate = rate_in
        outs = self._resampler.resample(frame)
        if not outs:
            return np.zeros(0, np.float32)
        return np.concatenate([o.to_ndarray().reshape(-1) for o in outs]).astype(np.float32)


def check_chunk(samples: np.ndarray, max_clipped_fraction: float = 0.01) -> str | None:
    """The reason to reject a chunk, or None. ``samples`` as on the wire (int16/float32)."""
    if samples.dtype == np.int16:
        clipped = np.count_nonzero((samples >= 32767) | (samples <= -32768))
    else:
        if not np.all(np.isfinite(samples)):
            return "samples contain NaN or inf"
        clipped = np.count_nonzero(np.abs(samples) >= 0.9999)
    frac = clipped / max(1, samples.size)
    if clipped >= 3 and frac > max_clipped_fraction:
        return f"clipped: {frac:.1%} of samples at full scale (limit {max_clipped_fraction:.1%})"
    return None
