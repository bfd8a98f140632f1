"""Trajectory shaping shared by the retargeter and the generators: resampling,
velocity limiting, clamping and calm blends to the rest pose (pure numpy)."""

from __future__ import annotations

import numpy as np

from common.joints import LOWER, REST_POSE, UPPER, VMAX, clamp

#: commanded speeds stay below this fraction of each joint's VMAX
VMAX_FRACTION = 0.9
#: stay this far (rad) inside the limits so no frame sits on a stop
LIMIT_MARGIN = 0.03


def smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def resample(times: np.ndarray, angles: np.ndarray, new_times: np.ndarray) -> np.ndarray:
    """Linear interpolation of every joint at ``new_times`` (held at the ends)."""
    return np.stack([np.interp(new_times, times, angles[:, j]) for j in range(angles.shape[1])], axis=1)


def moving_average(angles: np.ndarray, width: int) -> np.ndarray:
    """Centred moving average over ``width`` frames (edges padded), a light low-pass
    before decimation."""
    if width <= 1 or len(angles) < 3:
        return angles
    pad = width // 2
    padded = np.pad(angles, ((pad, width - 1 - pad), (0, 0)), mode="edge")
    kernel = np.ones(width) / width
    return np.stack([np.convolve(padded[:, j], kernel, mode="valid") for j in range(angles.shape[1])], axis=1)


def limit_velocity(times: np.ndarray, angles: np.ndarray, fraction: float = VMAX_FRACTION) -> tuple[np.ndarray, int]:
    """Clip each step so no joint moves faster than ``fraction`` x VMAX; returns
    the limited angles and how many frames had to be slowed."""
    out = np.array(angles, dtype=float, copy=True)
    limited = 0
    dts = np.diff(times)
    for k, dt in enumerate(dts, start=1):
        cap = VMAX * fraction * dt
        step = out[k] - out[k - 1]
        clipped = np.clip(step, -cap, cap)
        if np.any(clipped != step):
            limited += 1
        out[k] = out[k - 1] + clipped
    return out, limited


def finish(times: np.ndarray, angles: np.ndarray, margin: float = LIMIT_MARGIN) -> tuple[np.ndarray, int]:
    """Clamp inside the limits (with ``margin``), then limit velocity; the result
    is always within common.joints limits and below VMAX."""
    a = clamp(np.asarray(angles, dtype=float), margin)
    a, limited = limit_velocity(np.asarray(times, dtype=float), a)
    return np.clip(a, LOWER, UPPER), limited


def blend_to_rest(
    times: np.ndarray, angles: np.ndarray, t_in: float, t_out: float, rest: np.ndarray = REST_POSE
) -> np.ndarray:
    """Start at ``rest`` and ease into the motion over ``t_in`` s, ease back to
    ``rest`` over the last ``t_out`` s (smoothstep weights)."""
    t = np.asarray(times, dtype=float)
    t_end = t[-1] if len(t) else 0.0
    w_in = smoothstep(t / t_in) if t_in > 0 else np.ones_like(t)
    w_out = smoothstep((t_end - t) / t_out) if t_out > 0 else np.ones_like(t)
    w = np.minimum(w_in, w_out)[:, None]
    return rest[None, :] + w * (np.asarray(angles, dtype=float) - rest[None, :])


def fit_to_duration(
    times: np.ndarray, angles: np.ndarray, duration: float, rate_hz: float, ease_s: float = 0.4
) -> tuple[np.ndarray, np.ndarray]:
    """Put a clip on the grid [0, duration] at ``rate_hz``: cut what runs past the
    end, hold the last pose if it is shorter, and ease in from / out to the rest pose."""
    duration = max(float(duration), 1.0 / rate_hz)
    n = max(2, int(round(duration * rate_hz)) + 1)
    grid = np.linspace(0.0, duration, n)
    a = resample(np.asarray(times, float) - float(times[0]), np.asarray(angles, float), grid)
    ease = min(ease_s, duration / 3)
    return grid, blend_to_rest(grid, a, ease, ease)
