"""Pepper as a stick figure, front and side, from its 12 joint angles.

Arms come from the forward kinematics in common.pepper; the head turns with HeadYaw
and HeadPitch about the neck, and everything above the hip leans with HipRoll and
HipPitch about a pivot below the torso. Points are metres in the torso frame
(x forward, y to the robot's left, z up), projected for a viewer in front of the robot
(horizontal y: its left arm is on the viewer's right) and on its right side
(horizontal x, forward to the right). The page only draws the lines it is sent.
"""

from __future__ import annotations

import numpy as np

from common.joints import INDEX, N_JOINTS
from common.pepper import NECK_OFFSET, arms_fk, rot_x, rot_y, rot_z

#: the hip pivot below the torso origin, and the base's footprint on the ground (drawing only)
HIP_PIVOT = np.array([0.0, 0.0, -0.25])
BASE_HALF_WIDTH = 0.24
GROUND_Z = -0.82
HEAD_RADIUS = 0.09
NOSE_LENGTH = 0.11


def figure_points(angles: np.ndarray) -> dict[str, list[list[float]]]:
    """Named 3-D polylines of the figure for one 12-joint pose."""
    a = np.asarray(angles, dtype=float)
    if a.shape != (N_JOINTS,) or not np.all(np.isfinite(a)):
        raise ValueError(f"need {N_JOINTS} finite angles, got shape {a.shape}")
    arms = arms_fk(a)
    lean = rot_x(a[INDEX["HipRoll"]]) @ rot_y(a[INDEX["HipPitch"]])

    def up(p: np.ndarray) -> np.ndarray:  # a torso-frame point after the hip's lean
        return HIP_PIVOT + lean @ (p - HIP_PIVOT)

    head_rot = rot_z(a[INDEX["HeadYaw"]]) @ rot_y(a[INDEX["HeadPitch"]])
    neck = NECK_OFFSET
    head = neck + head_rot @ np.array([0.0, 0.0, HEAD_RADIUS])
    nose = head + head_rot @ np.array([NOSE_LENGTH, 0.0, 0.0])
    lines = {
        "spine": [HIP_PIVOT, up(np.zeros(3)), up(neck)],
        "shoulders": [up(arms["R"].shoulder), up(np.array([0.0, 0.0, arms["L"].shoulder[2]])), up(arms["L"].shoulder)],
        "head": [up(neck), up(head)],
        "nose": [up(head), up(nose)],
        "base": [
            np.array([0.0, -BASE_HALF_WIDTH, GROUND_Z]),
            HIP_PIVOT,
            np.array([0.0, BASE_HALF_WIDTH, GROUND_Z]),
        ],
    }
    for side in ("L", "R"):
        arm = arms[side]
        lines[f"{side}arm"] = [up(arm.shoulder), up(arm.elbow), up(arm.wrist)]
    return {name: [[float(v) for v in p] for p in pts] for name, pts in lines.items()}


def project(points: dict[str, list[list[float]]], view: str) -> dict[str, list[list[float]]]:
    """2-D polylines for ``view`` "front" or "side": (horizontal, up) in metres, rounded to 0.1 mm."""
    if view == "front":
        axis, sign = 1, 1.0
    elif view == "side":
        axis, sign = 0, 1.0
    else:
        raise ValueError(f"view must be 'front' or 'side', got {view!r}")
    return {name: [[round(sign * p[axis], 4), round(p[2], 4)] for p in pts] for name, pts in points.items()}


def figure(angles: np.ndarray) -> dict[str, object]:
    """What the page draws: front and side polylines, and the head's radius."""
    pts = figure_points(angles)
    return {"front": project(pts, "front"), "side": project(pts, "side"), "head_radius": HEAD_RADIUS}
