"""Frame by frame: landmarks -> 12 angles, with either mapping method.

``Mimic.step(t, obs)`` returns a ``Step`` with the output angles (limits respected),
whether a person was there, and the person's limb directions (for fidelity). The
world-3d method runs the geometric mapping then the tracker (smoothing, hold/relax,
speed limit); reference-2d reproduces the reference package's behaviour.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from common.joints import INDEX, clamp
from services.mimic.filters import PoseTracker, TrackOptions
from services.mimic.landmarks import PoseObs
from services.mimic.mapping import MapOptions, map_pose, person_limbs
from services.mimic.reference2d import Reference2D

METHODS = ("world-3d", "reference-2d")


@dataclass
class Step:
    t: float
    angles: np.ndarray
    person: bool
    raw: np.ndarray | None = None  #: the frame's own mapping before temporal handling
    seen: int = 0
    limbs: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)


class Mimic:
    def __init__(
        self,
        method: str,
        neutral: np.ndarray,
        map_opts: MapOptions | None = None,
        track_opts: TrackOptions | None = None,
    ):
        if method not in METHODS:
            raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
        self.method = method
        self.neutral = np.array(neutral, dtype=float)
        self.map_opts = map_opts or MapOptions()
        self.tracker = PoseTracker(self.neutral, track_opts)
        self.reference = Reference2D(self.neutral)

    def step(self, t: float, obs: PoseObs | None) -> Step:
        limbs = person_limbs(obs, self.map_opts) if obs is not None else {}
        if self.method == "reference-2d":
            angles = self.reference.map(obs)
            return Step(t, angles, obs is not None, angles.copy(), 12 if obs is not None else 0, limbs)
        if obs is None:
            out = self.tracker.update(t, self.tracker.out, np.zeros(len(self.neutral), dtype=bool))
            return Step(t, out, False, None, 0, {})
        hints = {s: float(self.tracker.out[INDEX[f"{s}ElbowYaw"]]) for s in ("L", "R")}
        mapped = map_pose(obs, self.map_opts, self.tracker.out, hints)
        out = self.tracker.update(t, mapped.angles, mapped.seen)
        return Step(t, clamp(out), True, mapped.angles, int(mapped.seen.sum()), limbs)
