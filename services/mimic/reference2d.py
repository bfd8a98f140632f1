"""The reference method (docs/pepper.md), re-implemented from its description only.

It works on 2-D image coordinates of the nose, shoulders, elbows, wrists and hips;
bone lengths and the head/torso ratios come from the first frame with a person;
depth is recovered orthographically and is always towards the camera
(sqrt(max(0, l^2 - |2-D bone|^2))), so towards/away are confused. Shoulder pitch is
the angle of the upper arm with its lateral coordinate zeroed, shoulder roll its
lateral angle, elbow roll the angle between upper arm and forearm, elbow yaw one
of three fixed values picked by rules; head and hip angles are ratios against the
first frame. Like the original it has no visibility check and no smoothing; a frame
without a person repeats the previous output (the original would fail).
"""

from __future__ import annotations

import math

import numpy as np

from common.joints import INDEX, LOWER, N_JOINTS, UPPER
from services.mimic.landmarks import (
    ARM,
    L_HIP,
    L_SHOULDER,
    NOSE,
    R_HIP,
    R_SHOULDER,
    PoseObs,
)


def _ratios(px: np.ndarray) -> dict[str, float]:
    ls, rs = px[L_SHOULDER], px[R_SHOULDER]
    sw = max(float(np.linalg.norm(ls - rs)), 1e-6)
    ms, mh = (ls + rs) / 2, (px[L_HIP] + px[R_HIP]) / 2
    return {
        "nose_x": (px[NOSE, 0] - ms[0]) / sw,
        "nose_y": (ms[1] - px[NOSE, 1]) / sw,
        "lean_x": (ms[0] - mh[0]) / sw,
        "torso": (mh[1] - ms[1]) / sw,
    }


class Reference2D:
    def __init__(self, neutral: np.ndarray):
        self.neutral = np.array(neutral, dtype=float)
        self.lengths: dict[str, tuple[float, float]] | None = None
        self.ref: dict[str, float] | None = None
        self.last = self.neutral.copy()

    @staticmethod
    def _vec3(a: np.ndarray, b: np.ndarray, length: float) -> np.ndarray:
        """Robot-frame vector a->b from pixels: lateral = image x (the person's left is
        the image right), up = -image y, forward = orthographic depth (>= 0)."""
        lat, up = b[0] - a[0], -(b[1] - a[1])
        depth = math.sqrt(max(0.0, length**2 - lat**2 - up**2))
        return np.array([depth, lat, up])

    def map(self, obs: PoseObs | None) -> np.ndarray:
        if obs is None:
            return self.last.copy()
        px = obs.pixels()
        if self.lengths is None:
            self.lengths = {
                s: (float(np.linalg.norm(px[e] - px[sh])), float(np.linalg.norm(px[w] - px[e])))
                for s, (sh, e, w) in ARM.items()
            }
            self.ref = _ratios(px)
        out = self.neutral.copy()
        for side, (sh, el, wr) in ARM.items():
            m = 1.0 if side == "L" else -1.0
            l1, l2 = self.lengths[side]
            u = self._vec3(px[sh], px[el], l1)
            f = self._vec3(px[el], px[wr], l2)
            pitch = math.atan2(-u[2], u[0])  # lateral coordinate zeroed
            roll = math.atan2(u[1], math.hypot(u[0], u[2]))
            nu, nf = np.linalg.norm(u), np.linalg.norm(f)
            bend = math.acos(float(np.clip(np.dot(u, f) / max(nu * nf, 1e-9), -1, 1)))
            # three discrete elbow yaws: forearm rising, forearm across the body, otherwise
            wrist_up = px[wr, 1] < px[el, 1]
            medial = m * (px[wr, 0] - px[el, 0]) < 0
            if wrist_up:
                yaw = -m * math.pi / 2
            elif medial:
                yaw = 0.0
            else:
                yaw = -m * math.pi
            for name, v in (
                ("ShoulderPitch", pitch),
                ("ShoulderRoll", roll),
                ("ElbowYaw", yaw),
                ("ElbowRoll", -m * bend),
            ):
                out[INDEX[side + name]] = v
        r, r0 = _ratios(px), self.ref or {}
        out[INDEX["HeadYaw"]] = math.asin(float(np.clip(2 * (r["nose_x"] - r0["nose_x"]), -1, 1)))
        out[INDEX["HeadPitch"]] = 2 * (r0["nose_y"] - r["nose_y"])
        out[INDEX["HipRoll"]] = -(r["lean_x"] - r0["lean_x"])
        ratio = r["torso"] / r0["torso"] if abs(r0["torso"]) > 1e-6 else 1.0
        out[INDEX["HipPitch"]] = math.acos(float(np.clip(ratio, -1, 1)))
        self.last = np.clip(out, LOWER, UPPER)
        assert self.last.shape == (N_JOINTS,)
        return self.last.copy()
