"""Synthetic people in the facing frame (x towards the camera, y person-left, z up)."""

from __future__ import annotations

import numpy as np

from services.mimic.landmarks import (
    L_EAR,
    L_ELBOW,
    L_HIP,
    L_SHOULDER,
    L_WRIST,
    NOSE,
    R_EAR,
    R_ELBOW,
    R_HIP,
    R_SHOULDER,
    R_WRIST,
    from_facing,
)

DIRS = {
    "down": np.array([0.0, 0, -1]),
    "forward": np.array([1.0, 0, 0]),
    "up": np.array([0.0, 0, 1]),
    "out_L": np.array([0.0, 1, 0]),
    "out_R": np.array([0.0, -1, 0]),
}


def person(left=("down", "down"), right=("down", "down"), lean=(0.0, 0.0), nose=(0.09, 0.0, 0.0), visibility=1.0):
    """left/right: (upper, fore) as names of DIRS or 3-vectors. lean: forward, left (m)."""

    def d(v):
        v = DIRS[v] if isinstance(v, str) else np.asarray(v, float)
        return v / np.linalg.norm(v)

    top = np.array([lean[0], lean[1], 0.5])
    pts = {L_HIP: [0, 0.12, 0], R_HIP: [0, -0.12, 0], L_SHOULDER: top + [0, 0.18, 0], R_SHOULDER: top + [0, -0.18, 0]}
    for sh, el, wr, (u, f) in ((L_SHOULDER, L_ELBOW, L_WRIST, left), (R_SHOULDER, R_ELBOW, R_WRIST, right)):
        pts[el] = np.asarray(pts[sh]) + 0.28 * d(u)
        pts[wr] = pts[el] + 0.25 * d(f)
    head = top + [0, 0, 0.15]
    pts[L_EAR], pts[R_EAR] = head + [0, 0.07, 0], head + [0, -0.07, 0]
    pts[NOSE] = head + np.array(nose) + [0, 0, -0.0126]  # 8 deg below the ear line, as measured
    return from_facing(pts, visibility)
