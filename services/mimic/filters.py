"""Temporal handling of the mapped angles: One Euro smoothing, hold-then-relax for
unseen joints, a speed limit so nothing ever jumps, and the joint limits.

``PoseTracker.update(t, angles, seen)`` takes one frame (seen[i] False when joint
i was not measured, e.g. the arm left the picture or nobody is there) and returns
the angles to use. An unseen joint holds its last value for ``hold_s``, then
relaxes towards the neutral pose with time constant ``relax_tau_s``; every joint's
change per frame is bounded by ``speed_fraction`` x its maximum velocity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from common.joints import LOWER, UPPER, VMAX


class OneEuro:
    """The One Euro filter (Casiez et al., CHI 2012), vectorised over joints."""

    def __init__(self, n: int, min_cutoff: float = 1.5, beta: float = 1.0, d_cutoff: float = 1.0):
        self.min_cutoff, self.beta, self.d_cutoff = min_cutoff, beta, d_cutoff
        self.x = np.zeros(n)
        self.dx = np.zeros(n)
        self.ready = np.zeros(n, dtype=bool)

    @staticmethod
    def _alpha(cutoff: np.ndarray | float, dt: float) -> np.ndarray:
        tau = 1.0 / (2 * math.pi * np.asarray(cutoff))
        return 1.0 / (1.0 + tau / dt)

    def reset(self, mask: np.ndarray, value: np.ndarray) -> None:
        self.x[mask] = value[mask]
        self.dx[mask] = 0.0
        self.ready[mask] = True

    def __call__(self, x: np.ndarray, dt: float, mask: np.ndarray) -> np.ndarray:
        """Filter the joints in ``mask``; the others keep their state."""
        x = np.asarray(x, dtype=float)
        new = mask & ~self.ready
        self.reset(new, x)
        upd = mask & ~new
        if dt > 0 and np.any(upd):
            dx = (x - self.x) / dt
            a_d = self._alpha(self.d_cutoff, dt)
            self.dx[upd] = (a_d * dx + (1 - a_d) * self.dx)[upd]
            a = self._alpha(self.min_cutoff + self.beta * np.abs(self.dx), dt)
            self.x[upd] = (a * x + (1 - a) * self.x)[upd]
        return self.x.copy()


@dataclass
class TrackOptions:
    min_cutoff: float = 1.5
    beta: float = 1.0
    d_cutoff: float = 1.0
    hold_s: float = 0.5
    relax_tau_s: float = 0.6
    speed_fraction: float = 0.9
    smooth: bool = True


class PoseTracker:
    def __init__(self, neutral: np.ndarray, opts: TrackOptions | None = None):
        self.opts = opts or TrackOptions()
        self.neutral = np.array(neutral, dtype=float)
        n = len(self.neutral)
        self.euro = OneEuro(n, self.opts.min_cutoff, self.opts.beta, self.opts.d_cutoff)
        self.out = self.neutral.copy()
        self.last_seen = np.full(n, -math.inf)
        self.was_seen = np.zeros(n, dtype=bool)
        self.t: float | None = None

    def update(self, t: float, angles: np.ndarray, seen: np.ndarray) -> np.ndarray:
        o = self.opts
        seen = np.asarray(seen, dtype=bool)
        dt = 0.0 if self.t is None else max(t - self.t, 0.0)
        first = self.t is None
        self.t = t
        # a joint coming back starts its filter from where the output is now
        back = seen & ~self.was_seen
        self.euro.reset(back, np.asarray(angles, dtype=float) if first else self.out)
        target = self.out.copy()
        if o.smooth:
            filt = self.euro(angles, dt, seen)
            target[seen] = filt[seen]
        else:
            target[seen] = np.asarray(angles, dtype=float)[seen]
        self.last_seen[seen] = t
        unseen = ~seen
        relax = unseen & (t - self.last_seen > o.hold_s)
        if np.any(relax) and dt > 0:
            k = 1.0 - math.exp(-dt / max(o.relax_tau_s, 1e-6))
            target[relax] = self.out[relax] + k * (self.neutral[relax] - self.out[relax])
        if first:  # the very first measurement may land anywhere: the trajectory starts there
            self.out = np.where(seen, target, self.out)
        else:
            lim = o.speed_fraction * VMAX * dt
            self.out = self.out + np.clip(target - self.out, -lim, lim)
        self.out = np.clip(self.out, LOWER, UPPER)
        self.was_seen = seen
        return self.out.copy()
