"""Pepper arm inverse kinematics: limb directions -> the 4 arm angles.

Given the upper-arm and forearm directions of one arm in the torso frame (x
forward, y robot-left, z up), ``solve_arm`` returns ShoulderPitch, ShoulderRoll,
ElbowYaw, ElbowRoll on Pepper's own chain (common.pepper), clipped into the
joint limits. Used by mimic (pose landmarks) and sgen (BVH bone directions), so a
source skeleton's rest pose never matters: only directions do.
"""

from __future__ import annotations

import math

import numpy as np

from common.joints import INDEX, LOWER, UPPER
from common.pepper import ELBOW_FIXED_PITCH, ELBOW_OFFSET, arm_fk, rot_y, rot_z

#: the elbow offset leans the upper arm outward by this angle (rad) in the roll plane
_ALPHA = math.atan2(ELBOW_OFFSET[1], ELBOW_OFFSET[0])
#: below this |sin(elbow roll)| the arm is nearly straight and elbow yaw is ill-defined
_STRAIGHT = 0.1
#: below this |cos| of the roll-plane angle the shoulder pitch no longer moves the upper arm
_GIMBAL = 0.1


def _unit(v: np.ndarray) -> np.ndarray | None:
    v = np.asarray(v, dtype=float)
    n = float(np.linalg.norm(v))
    if not np.isfinite(n) or n < 1e-9:
        return None
    return v / n


def _limits(side: str, joint: str) -> tuple[float, float]:
    i = INDEX[f"{side}{joint}"]
    return float(LOWER[i]), float(UPPER[i])


def _clip(side: str, joint: str, value: float) -> float:
    lo, hi = _limits(side, joint)
    return float(min(max(value, lo), hi))


def _shoulder_branches(side: str, m: float, u: np.ndarray) -> list[tuple[float, float]]:
    """Ry(sp) Rz(sr) (cos a, m sin a, 0) = u: sr + m a is b = asin(u_y), pi - b
    or -pi - b (which one is in range depends on the side); each is returned with
    its pitch, clipped into the limits."""
    b = math.asin(float(np.clip(u[1], -1.0, 1.0)))
    out = []
    for phi in (b, math.pi - b, -math.pi - b):  # phi = sr + m * alpha
        c = math.cos(phi)
        sp = math.atan2(-u[2] / c, u[0] / c) if abs(c) > 1e-9 else math.pi / 2
        sp = (sp + math.pi) % (2 * math.pi) - math.pi
        sr = _clip(side, "ShoulderRoll", phi - m * _ALPHA)
        out.append((_clip(side, "ShoulderPitch", sp), sr))
        if abs(c) < _GIMBAL:
            # the upper arm lies (nearly) on the pitch axis, so any pitch fits it:
            # offer a sweep and let the forearm decide
            lo, hi = _limits(side, "ShoulderPitch")
            out += [(float(p), sr) for p in np.linspace(lo, hi, 49)]
    return out


def _solve_elbow(side: str, m: float, sp: float, sr: float, f: np.ndarray, hint: float) -> tuple[float, float]:
    r = rot_y(sp) @ rot_z(sr) @ rot_y(ELBOW_FIXED_PITCH)
    f2 = r.T @ f  # forearm in the elbow frame before yaw and roll
    er = -m * math.acos(float(np.clip(f2[0], -1.0, 1.0)))  # left negative when bent
    s = math.sin(er)
    ey = math.atan2(f2[2] / s, f2[1] / s) if abs(s) > 1e-6 else hint
    # near-straight the yaw hardly changes the limb: fade towards the hint
    w = min(abs(s) / _STRAIGHT, 1.0)
    d = (ey - hint + math.pi) % (2 * math.pi) - math.pi
    ey = (hint + w * d + math.pi) % (2 * math.pi) - math.pi
    return _clip(side, "ElbowYaw", ey), _clip(side, "ElbowRoll", er)


def solve_arm(
    side: str, upper_dir: np.ndarray, fore_dir: np.ndarray, yaw_hint: float | None = None
) -> tuple[float, float, float, float]:
    """(shoulder pitch, shoulder roll, elbow yaw, elbow roll) for one arm.

    Of the two shoulder branches, the one whose clipped solution puts both limbs
    closest to the wanted directions wins. ``yaw_hint`` is used for elbow yaw
    when the arm is nearly straight (the yaw then does not change the limb's
    direction); by default the neutral -+pi/2."""
    if side not in ("L", "R"):
        raise ValueError(f"side must be 'L' or 'R', got {side!r}")
    m = 1.0 if side == "L" else -1.0
    hint = yaw_hint if yaw_hint is not None else -m * math.pi / 2
    u = _unit(upper_dir)
    f = _unit(fore_dir)
    if u is None:
        raise ValueError("upper-arm direction must be a finite non-zero vector")
    best: tuple[float, tuple[float, float, float, float]] | None = None
    for sp, sr in _shoulder_branches(side, m, u):
        if f is None:
            sol = (sp, sr, _clip(side, "ElbowYaw", hint), _clip(side, "ElbowRoll", 0.0))
        else:
            sol = (sp, sr, *_solve_elbow(side, m, sp, sr, f, hint))
        pts = arm_fk(side, *sol)
        score = float(np.dot(pts.upper_dir, u)) + (float(np.dot(pts.fore_dir, f)) if f is not None else 0.0)
        if best is None or score > best[0] + 1e-9:
            best = (score, sol)
    assert best is not None
    return best[1]


def solve_arms(
    dirs: dict[str, tuple[np.ndarray, np.ndarray]], base: np.ndarray, yaw_hints: dict[str, float] | None = None
) -> np.ndarray:
    """Write both arms' solutions into a copy of the 12-joint ``base`` pose."""
    out = np.array(base, dtype=float, copy=True)
    for side, (u, f) in dirs.items():
        hint = (yaw_hints or {}).get(side)
        sp, sr, ey, er = solve_arm(side, u, f, hint)
        out[INDEX[f"{side}ShoulderPitch"]] = sp
        out[INDEX[f"{side}ShoulderRoll"]] = sr
        out[INDEX[f"{side}ElbowYaw"]] = ey
        out[INDEX[f"{side}ElbowRoll"]] = er
    return out
