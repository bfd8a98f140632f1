"""Speech prosody for gesture timing (numpy/scipy, no model): energy, pitch, onsets.

At a 10 ms hop: RMS energy (dB), a voiced-frame pitch track (normalised
autocorrelation, 70-400 Hz) and an onset strength (half-wave rectified rise of
log energy in the 250-4000 Hz speech band, smoothed). Onsets are its peaks above
an adaptive threshold, at least ``min_gap_s`` apart: syllable nuclei starting.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import scipy.fft
from scipy.ndimage import median_filter
from scipy.signal import find_peaks

log = logging.getLogger(__name__)

HOP_S = 0.01
WIN_S = 0.032


class AudioError(ValueError):
    """Audio that cannot be used, with a one-line reason."""


@dataclass
class Prosody:
    hop_s: float
    energy_db: np.ndarray  #: (frames,) RMS in dB re full scale
    pitch_hz: np.ndarray  #: (frames,) 0 where unvoiced
    onset_strength: np.ndarray  #: (frames,) >= 0
    onsets: np.ndarray  #: onset times (s)
    onset_weights: np.ndarray  #: (onsets,) in [0, 1]: how strong/stressed each onset is
    duration: float

    @property
    def speech_fraction(self) -> float:
        if not len(self.energy_db):
            return 0.0
        return float(np.mean(self.energy_db > self.energy_db.max() - 35.0))


def to_float_mono(samples: np.ndarray) -> np.ndarray:
    """int16 / float PCM (mono or (n, channels)) -> float32 mono in [-1, 1]."""
    a = np.asarray(samples)
    if a.ndim == 2:
        a = a.mean(axis=1)
    if a.ndim != 1:
        raise AudioError(f"audio must be mono or (samples, channels), got shape {a.shape}")
    if a.dtype == np.int16:
        return a.astype(np.float32) / 32768.0
    if a.dtype.kind not in "f":
        raise AudioError(f"audio must be int16 or float, got {a.dtype}")
    a = a.astype(np.float32)
    if not np.all(np.isfinite(a)):
        raise AudioError("audio contains NaN or inf")
    return a


_BLOCK = 512  #: frames analysed at a time


def _frames(x: np.ndarray, win: int, hop: int) -> np.ndarray:
    """(n, win) views of ``x`` every ``hop`` samples (no copy)."""
    pad = np.pad(x, (0, max(0, win - len(x))))
    return np.lib.stride_tricks.sliding_window_view(pad, win)[::hop]


def analyse(samples: np.ndarray, sample_rate: int, min_gap_s: float = 0.12) -> Prosody:
    """Energy, pitch and onsets of one sentence."""
    if sample_rate < 4000 or sample_rate > 192000:
        raise AudioError(f"sample rate {sample_rate} Hz out of range (4000..192000)")
    x = to_float_mono(samples)
    duration = len(x) / sample_rate
    hop, win = int(round(HOP_S * sample_rate)), int(round(WIN_S * sample_rate))
    if len(x) < win:
        empty = np.zeros(0)
        return Prosody(HOP_S, empty, empty, empty, empty, empty, duration)
    frames = _frames(x, win, hop)
    nfft = 1 << int(np.ceil(np.log2(2 * win)))
    freqs = np.fft.rfftfreq(nfft, 1.0 / sample_rate)
    band = (freqs >= 250) & (freqs <= 4000)
    hann = np.hanning(win)[None, :]
    n = len(frames)
    energy_db, band_db, lag, peak = np.zeros(n), np.zeros(n), np.zeros(n, int), np.zeros(n)
    for i in range(0, n, _BLOCK):  # per frame, in blocks that stay in cache: a long sentence costs linearly
        fr = frames[i : i + _BLOCK] * hann
        rms = np.sqrt(np.mean(fr**2, axis=1) + 1e-12)
        energy_db[i : i + _BLOCK] = 20 * np.log10(rms + 1e-9)
        z = scipy.fft.rfft(fr, nfft, axis=1)
        spec = z.real**2 + z.imag**2
        band_db[i : i + _BLOCK] = 10 * np.log10(spec[:, band].sum(axis=1) + 1e-10)
        lag[i : i + _BLOCK], peak[i : i + _BLOCK] = _autocorr_peak(spec, sample_rate, nfft)
    voiced = (peak > 0.45) & (energy_db > energy_db.max() - 30.0) & (lag > 0)
    pitch = np.where(voiced, sample_rate / np.maximum(lag, 1), 0.0)
    # onset strength: rise of band energy over 20 ms, floored at a noise gate
    floor = band_db.max() - 45.0
    gated = np.maximum(band_db, floor)
    rise = np.maximum(gated[2:] - gated[:-2], 0.0)
    strength = np.convolve(np.concatenate([[0, 0], rise]), np.ones(3) / 3, mode="same")
    onsets, weights = _pick(strength, energy_db, pitch, min_gap_s)
    return Prosody(HOP_S, energy_db, pitch, strength, onsets, weights, duration)


def _autocorr_peak(spec: np.ndarray, sr: int, nfft: int) -> tuple[np.ndarray, np.ndarray]:
    """Per frame, the lag (samples) of the autocorrelation's peak for F0 in 70-400 Hz and
    its normalised height (inverse FFT of the power spectrum); lag 0: no such range."""
    ac = scipy.fft.irfft(spec, nfft, axis=1)
    ac = ac / np.maximum(ac[:, :1], 1e-12)
    lo, hi = int(sr / 400), min(int(sr / 70), ac.shape[1] - 1)
    if hi <= lo:
        return np.zeros(len(spec), int), np.zeros(len(spec))
    seg = ac[:, lo:hi]
    lag = np.argmax(seg, axis=1) + lo
    return lag, seg[np.arange(len(seg)), lag - lo]


def _pick(
    strength: np.ndarray, energy_db: np.ndarray, pitch: np.ndarray, min_gap_s: float
) -> tuple[np.ndarray, np.ndarray]:
    if not len(strength) or strength.max() <= 0:
        return np.zeros(0), np.zeros(0)
    # adaptive threshold: local median + a share of the clip's range
    local = median_filter(strength, size=51, mode="nearest")
    thr = local + 0.12 * strength.max()
    peaks, _ = find_peaks(strength, height=thr, distance=max(1, int(round(min_gap_s / HOP_S))))
    if not len(peaks):
        return np.zeros(0), np.zeros(0)
    # weight: onset strength, the energy just after it and a raised pitch (stress cues)
    after = np.array([energy_db[p : p + 10].max() for p in peaks])
    e = (after - energy_db.max() + 30.0) / 30.0
    voiced = pitch[pitch > 0]
    f0 = np.array([pitch[p : p + 15].max() for p in peaks])
    pr = np.clip((f0 - np.median(voiced)) / (np.std(voiced) + 1e-6), -1, 2) / 2 if len(voiced) > 5 else 0.0
    s = strength[peaks] / strength.max()
    w = np.clip(0.5 * s + 0.3 * np.clip(e, 0, 1) + 0.2 * (0.5 + np.asarray(pr)), 0.0, 1.0)
    return peaks * HOP_S + WIN_S / 2 - HOP_S, w  # frame index -> time of the rise
