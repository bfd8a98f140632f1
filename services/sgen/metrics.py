"""Objective measures of a gesture trajectory (``medgest sgen report``).

- beat alignment: kinematic beats are the local minima of the joint speed (where a
  stroke stops), with prominence; each is scored exp(-d^2 / 2 sigma^2) against the
  nearest audio onset (services.sgen.prosody), averaged (the dance/gesture "beat
  align score" form). ``random_baseline`` is the same score for as many beats placed
  uniformly at random over the trajectory (mean of many seeded draws).
- mean absolute jerk (rad/s^3, on a uniform 50 Hz monotone-cubic resampling, all 12 joints),
- the fraction of frames with any joint within ``at_limit_tol`` of a limit,
- the peak speed of each joint and its ratio to VMAX.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.signal import find_peaks

from common.joints import JOINT_NAMES, LOWER, UPPER, VMAX

SIGMA_S = 0.05
AT_LIMIT_TOL = 0.01
JERK_RATE_HZ = 50.0


def joint_speed(times: np.ndarray, angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(mid-times, speed): the norm of the joint-velocity vector between frames,
    each joint scaled by its VMAX so head and hips count like arms."""
    dt = np.diff(times)
    v = np.diff(angles, axis=0) / dt[:, None] / VMAX[None, :]
    return (times[:-1] + times[1:]) / 2, np.linalg.norm(v, axis=1)


def motion_beats(times: np.ndarray, angles: np.ndarray, prominence: float = 0.25) -> np.ndarray:
    """Times of speed minima whose dip is at least ``prominence`` x the peak speed."""
    if len(times) < 4:
        return np.zeros(0)
    tm, s = joint_speed(times, angles)
    if s.max() <= 1e-9:
        return np.zeros(0)
    idx, _ = find_peaks(-s, prominence=prominence * s.max())
    return tm[idx]


def align_score(beats: np.ndarray, onsets: np.ndarray, sigma: float = SIGMA_S) -> float | None:
    if not len(beats) or not len(onsets):
        return None
    d = np.min(np.abs(beats[:, None] - onsets[None, :]), axis=1)
    return float(np.mean(np.exp(-(d**2) / (2 * sigma**2))))


def random_baseline(
    n_beats: int, t0: float, t1: float, onsets: np.ndarray, draws: int = 500, seed: int = 0, sigma: float = SIGMA_S
) -> float | None:
    if n_beats == 0 or not len(onsets) or t1 <= t0:
        return None
    rng = np.random.default_rng(seed)
    scores = [align_score(rng.uniform(t0, t1, n_beats), onsets, sigma) for _ in range(draws)]
    return float(np.mean([s for s in scores if s is not None]))


def mean_abs_jerk(times: np.ndarray, angles: np.ndarray, rate: float = JERK_RATE_HZ) -> float:
    if len(times) < 4 or times[-1] - times[0] < 4 / rate:
        return 0.0
    grid = np.arange(times[0], times[-1], 1.0 / rate)
    a = PchipInterpolator(times, angles, axis=0)(grid)  # smooth, no overshoot between frames
    jerk = np.diff(a, n=3, axis=0) * rate**3
    return float(np.mean(np.abs(jerk)))


def report(times: np.ndarray, angles: np.ndarray, onsets: np.ndarray | None = None) -> dict[str, Any]:
    """Every measure of one trajectory; beat alignment only when onsets are given."""
    times, angles = np.asarray(times, float), np.asarray(angles, float)
    at_limit = (np.abs(angles - LOWER) <= AT_LIMIT_TOL) | (np.abs(angles - UPPER) <= AT_LIMIT_TOL)
    if len(times) > 1:
        vel = np.abs(np.diff(angles, axis=0)) / np.diff(times)[:, None]
        peak = vel.max(axis=0)
    else:
        peak = np.zeros(len(JOINT_NAMES))
    out: dict[str, Any] = {
        "frames": int(len(times)),
        "duration_s": round(float(times[-1] - times[0]), 4) if len(times) else 0.0,
        "mean_abs_jerk": round(mean_abs_jerk(times, angles), 4),
        "frac_frames_at_limit": round(float(np.mean(at_limit.any(axis=1))), 4),
        "frac_at_limit_per_joint": {n: round(float(f), 4) for n, f in zip(JOINT_NAMES, at_limit.mean(axis=0))},
        "peak_velocity": {n: round(float(v), 4) for n, v in zip(JOINT_NAMES, peak)},
        "peak_velocity_ratio": round(float(np.max(peak / VMAX)), 4),
        "over_vmax_joints": [n for n, v, m in zip(JOINT_NAMES, peak, VMAX) if v > m + 1e-9],
        "out_of_limits_frames": int(np.sum(np.any((angles < LOWER - 1e-9) | (angles > UPPER + 1e-9), axis=1))),
    }
    beats = motion_beats(times, angles)
    out["motion_beats"] = int(len(beats))
    if onsets is not None:
        score = align_score(beats, onsets)
        base = random_baseline(len(beats), float(times[0]), float(times[-1]), onsets)
        out["beat_alignment"] = {
            "score": None if score is None else round(score, 4),
            "random_baseline": None if base is None else round(base, 4),
            "sigma_s": SIGMA_S,
            "onsets": int(len(onsets)),
            "motion_beats": int(len(beats)),
        }
    return out
