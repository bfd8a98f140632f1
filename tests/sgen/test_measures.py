"""Prosody (onsets, pitch) on synthetic signals and the report's measures."""

from __future__ import annotations

import numpy as np
import pytest

from common.joints import LOWER, REST_POSE, UPPER, VMAX
from services.sgen.metrics import (
    align_score,
    mean_abs_jerk,
    motion_beats,
    random_baseline,
    report,
)
from services.sgen.prosody import AudioError, analyse

SR = 16000


def tone_bursts(times, f0=150.0, dur=0.15, total=3.0):
    t = np.arange(int(total * SR)) / SR
    x = np.zeros_like(t)
    for t0 in times:
        m = (t >= t0) & (t < t0 + dur)
        x[m] = sum(np.sin(2 * np.pi * f0 * k * t[m]) / k for k in range(1, 8))
    return (0.3 * x / np.abs(x).max() * 32767).astype(np.int16)


def test_onsets_found_at_the_bursts_and_pitch_measured():
    starts = [0.3, 0.8, 1.25, 1.9, 2.5]
    p = analyse(tone_bursts(starts), SR)
    assert len(p.onsets) == len(starts)
    assert np.max(np.abs(p.onsets - np.array(starts))) < 0.03
    voiced = p.pitch_hz[p.pitch_hz > 0]
    assert abs(np.median(voiced) - 150.0) < 8.0
    assert np.all((p.onset_weights >= 0) & (p.onset_weights <= 1))


def test_bad_audio_rejected():
    with pytest.raises(AudioError):
        analyse(np.zeros(100, np.int16), 100)
    with pytest.raises(AudioError):
        analyse(np.array([0.0, np.nan, 0.1], np.float32), SR)


def oscillation(stop_times, total=4.0, rate=50.0):
    """A joint that stops (speed 0) exactly at ``stop_times``: a cosine between stops."""
    t = np.arange(0, total, 1 / rate)
    a = np.tile(REST_POSE, (len(t), 1))
    knots = np.concatenate([[0.0], stop_times, [total]])
    vals = np.array([0.8 if k % 2 else 1.2 for k in range(len(knots))])
    i = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(knots) - 2)
    s = (t - knots[i]) / (knots[i + 1] - knots[i])
    a[:, 2] = vals[i] + (vals[i + 1] - vals[i]) * (1 - np.cos(np.pi * s)) / 2
    return t, a


def test_motion_beats_and_alignment():
    stops = np.array([0.6, 1.3, 2.0, 2.9, 3.4])
    t, a = oscillation(stops)
    beats = motion_beats(t, a)
    assert len(beats) == len(stops) and np.max(np.abs(beats - stops)) < 0.03
    assert align_score(beats, stops) > 0.85
    base = random_baseline(len(beats), 0, 4.0, stops)
    assert base < 0.5
    assert align_score(beats, stops + 0.2) < 0.05
    assert align_score(np.zeros(0), stops) is None


def test_report_measures():
    t, a = oscillation(np.array([1.0, 2.0, 3.0]))
    a[:, 3] = UPPER[3] - 0.05
    a[:10, 3] = UPPER[3]  # ten frames with LShoulderRoll at its stop
    rep = report(t, a, onsets=np.array([1.0, 2.0, 3.0]))
    assert abs(rep["frac_frames_at_limit"] - 10 / len(t)) < 1e-9
    assert rep["frac_at_limit_per_joint"]["LShoulderRoll"] > 0
    assert rep["over_vmax_joints"] == [] and 0 < rep["peak_velocity_ratio"] < 1
    assert rep["beat_alignment"]["score"] > rep["beat_alignment"]["random_baseline"]
    assert rep["out_of_limits_frames"] == 0
    fast = a.copy()
    fast[25, 2] += 1.0
    rep2 = report(t, fast)
    assert "LShoulderPitch" in rep2["over_vmax_joints"] and rep2["peak_velocity_ratio"] > 1
    assert "beat_alignment" not in rep2
    # jerk: a ramp has none, a wiggle has some
    ramp = np.tile(REST_POSE, (len(t), 1))
    ramp[:, 2] = np.linspace(0.5, 1.5, len(t))
    assert mean_abs_jerk(t, ramp) < 1e-6
    assert mean_abs_jerk(t, a) > 0.1
    bad = np.tile(LOWER - 0.1, (len(t), 1))
    assert report(t, bad)["out_of_limits_frames"] == len(t)
    assert np.all(VMAX > 0)
