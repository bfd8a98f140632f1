"""Pepper's arm kinematics (docs/pepper.md), shared by mimic, sgen and motion.

Frames: the torso frame has x forward, y to the robot's left, z up. Each arm is
ShoulderPitch (about y) -> ShoulderRoll (about z) -> upper arm to the elbow ->
a fixed pitch of -0.157 rad -> ElbowYaw (about x) -> ElbowRoll (about z) ->
forearm to the wrist. The right arm mirrors the left in y.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from common.joints import INDEX

SHOULDER_OFFSET = np.array([-0.057, 0.14974, 0.08682])
ELBOW_OFFSET = np.array([0.1812, 0.015, 0.00013])
ELBOW_FIXED_PITCH = -0.157079
FOREARM_LENGTH = 0.15 + 0.025  # wrist + hand to the gripper
NECK_OFFSET = np.array([-0.038, 0.0, 0.1699])


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


@dataclass(frozen=True)
class ArmPoints:
    """Shoulder, elbow and wrist positions (torso frame, metres) of one arm."""

    shoulder: np.ndarray
    elbow: np.ndarray
    wrist: np.ndarray

    @property
    def upper_dir(self) -> np.ndarray:
        v = self.elbow - self.shoulder
        return v / np.linalg.norm(v)

    @property
    def fore_dir(self) -> np.ndarray:
        v = self.wrist - self.elbow
        return v / np.linalg.norm(v)


def arm_fk(side: str, sp: float, sr: float, ey: float, er: float) -> ArmPoints:
    """Forward kinematics of one arm ("L" or "R") from its four joint angles."""
    if side not in ("L", "R"):
        raise ValueError(f"side must be 'L' or 'R', got {side!r}")
    m = 1.0 if side == "L" else -1.0
    mirror = np.array([1.0, m, 1.0])
    shoulder = SHOULDER_OFFSET * mirror
    r_sh = rot_y(sp) @ rot_z(sr)
    elbow = shoulder + r_sh @ (ELBOW_OFFSET * mirror)
    r_el = r_sh @ rot_y(ELBOW_FIXED_PITCH) @ rot_x(ey) @ rot_z(er)
    wrist = elbow + r_el @ np.array([FOREARM_LENGTH, 0.0, 0.0])
    return ArmPoints(shoulder, elbow, wrist)


def arms_fk(angles: np.ndarray) -> dict[str, ArmPoints]:
    """Both arms' points for one 12-joint pose (common.joints order)."""
    a = np.asarray(angles, dtype=float)
    out = {}
    for side in ("L", "R"):
        out[side] = arm_fk(
            side,
            a[INDEX[f"{side}ShoulderPitch"]],
            a[INDEX[f"{side}ShoulderRoll"]],
            a[INDEX[f"{side}ElbowYaw"]],
            a[INDEX[f"{side}ElbowRoll"]],
        )
    return out


def angle_between_deg(u: np.ndarray, v: np.ndarray) -> float:
    """Angle in degrees between two 3-vectors (0 when either is zero-length)."""
    nu, nv = np.linalg.norm(u), np.linalg.norm(v)
    if nu < 1e-12 or nv < 1e-12:
        return 0.0
    c = float(np.clip(np.dot(u, v) / (nu * nv), -1.0, 1.0))
    return float(np.degrees(np.arccos(c)))
