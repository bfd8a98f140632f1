"""Pepper's 12 gesture joints, in the one order used everywhere (docs/pepper.md).

Messages, trajectory files and plots all use ``JOINT_NAMES`` order. Limits come
from the ros-naoqi pepper_description URDF / NAOqi 2.5 joint pages.
"""

from __future__ import annotations

import math

import numpy as np

JOINT_NAMES: tuple[str, ...] = (
    "HeadYaw",
    "HeadPitch",
    "LShoulderPitch",
    "LShoulderRoll",
    "LElbowYaw",
    "LElbowRoll",
    "RShoulderPitch",
    "RShoulderRoll",
    "RElbowYaw",
    "RElbowRoll",
    "HipRoll",
    "HipPitch",
)
N_JOINTS = len(JOINT_NAMES)
INDEX = {name: i for i, name in enumerate(JOINT_NAMES)}

#: Lower / upper position limits (rad) and maximum velocity (rad/s).
LOWER = np.array(
    [
        -2.08567,
        -0.706858,
        -2.08567,
        0.00872665,
        -2.08567,
        -1.56207,
        -2.08567,
        -1.56207,
        -2.08567,
        0.00872665,
        -0.514872,
        -1.03847,
    ]
)
UPPER = np.array(
    [
        2.08567,
        0.637045,
        2.08567,
        1.56207,
        2.08567,
        -0.00872665,
        2.08567,
        -0.00872665,
        2.08567,
        1.56207,
        0.514872,
        1.03847,
    ]
)
VMAX = np.array(
    [7.33998, 9.22756, 7.33998, 9.22756, 7.33998, 9.22756, 7.33998, 9.22756, 7.33998, 9.22756, 2.27032, 2.93276]
)
for _a in (LOWER, UPPER, VMAX):
    _a.setflags(write=False)

#: The paper's safe pose: arms hanging (shoulder pitch pi/2), elbow yaws -+pi/2,
#: everything else 0 -- clipped into the limits (the roll joints cannot reach 0).
SAFE_POSE = np.clip(
    np.array([0.0, 0.0, math.pi / 2, 0.0, -math.pi / 2, 0.0, math.pi / 2, 0.0, math.pi / 2, 0.0, 0.0, 0.0]),
    LOWER,
    UPPER,
)
#: A calm rest between sentences: arms down and slightly out, elbows a little bent.
REST_POSE = np.array([0.0, -0.1, 1.45, 0.12, -1.2, -0.35, 1.45, -0.12, 1.2, 0.35, 0.0, 0.0])
SAFE_POSE.setflags(write=False)
REST_POSE.setflags(write=False)


def clamp(angles: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """Clip ``angles`` (..., 12) into the limits shrunk by ``margin`` rad."""
    return np.clip(angles, LOWER + margin, UPPER - margin)


def within_limits(angles: np.ndarray, tol: float = 1e-9) -> bool:
    """True when every position of ``angles`` (..., 12) is inside the limits."""
    a = np.asarray(angles, dtype=float)
    return bool(np.all(np.isfinite(a)) and np.all(a >= LOWER - tol) and np.all(a <= UPPER + tol))
