"""The paper's time handling: keep every Nth frame (plus the last) and play them so
the gesture lasts as long as the clip or window it came from."""

from __future__ import annotations

from typing import Any

import numpy as np


def keyframe_indices(n: int, every: int) -> np.ndarray:
    """0, N, 2N, ... and the last index (each once)."""
    if every < 1:
        raise ValueError("every must be >= 1")
    if n <= 0:
        return np.zeros(0, dtype=int)
    idx = list(range(0, n, every))
    if idx[-1] != n - 1:
        idx.append(n - 1)
    return np.array(idx, dtype=int)


def clip_keyframes(angles: np.ndarray, fps: float, every: int) -> tuple[np.ndarray, np.ndarray]:
    """A video's frames -> keyframe (times, angles); times = frame index / fps, so the
    played duration equals the clip's (first to last frame)."""
    idx = keyframe_indices(len(angles), every)
    return idx / float(fps), np.asarray(angles)[idx]


def window_trajectory(
    times: np.ndarray, angles: np.ndarray, person: np.ndarray, t0: float, t1: float, every: int, neutral: np.ndarray
) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    """Keyframes of the buffered frames of [t0, t1] with times from 0 to t1 - t0.

    Frame times are kept relative to t0 and the first/last keyframes are pinned to 0
    and t1 - t0, so the played duration equals the window's. A window without any
    person (or without frames) holds the neutral pose for the window's duration."""
    dur = max(float(t1 - t0), 0.0)
    n = len(times)
    n_person = int(np.count_nonzero(person)) if n else 0
    info: dict[str, Any] = {"frames": n, "frames_with_person": n_person, "keyframe_every": every}
    if n == 0 or n_person == 0:
        pose = np.asarray(neutral, dtype=float)
        if dur > 0:
            return np.array([0.0, dur]), np.stack([pose, pose]), info
        return np.array([0.0]), pose[None, :].copy(), info
    idx = keyframe_indices(n, every)
    kt = np.asarray(times, dtype=float)[idx] - t0
    ka = np.asarray(angles, dtype=float)[idx]
    kt[0] = 0.0
    if len(kt) > 1:
        kt[-1] = dur
    # strictly increasing even for duplicate/degenerate stamps
    keep = np.concatenate([[True], np.diff(kt) > 1e-6])
    kt, ka = kt[keep], ka[keep]
    if len(kt) == 1 and dur > 0:  # one frame: hold it for the window
        kt, ka = np.array([0.0, dur]), np.stack([ka[0], ka[0]])
    info["keyframes"] = len(kt)
    return kt, ka, info
