"""World-3d mapping: MediaPipe metric world landmarks -> Pepper's 12 angles.

A torso frame is built from the shoulders and hips (x forward, y the person's left,
z up, like Pepper's torso frame). The person's upper-arm and forearm vectors are
expressed in it and solved on Pepper's own arm chain (common.pepper_ik). The person
faces the camera and the robot does what the person does: the person's LEFT arm
drives the robot's LEFT arm (it looks mirrored to the person, like a mirror would).
Head yaw/pitch come from nose vs. ears in the torso frame; hip roll/pitch from the
torso's lean against the camera's vertical. Unseen groups are reported, not guessed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from common.joints import INDEX, LOWER, N_JOINTS, UPPER
from common.pepper import arm_fk
from common.pepper_ik import solve_arm
from services.mimic.landmarks import (
    ARM,
    HEAD,
    HIPS,
    L_EAR,
    L_HIP,
    L_SHOULDER,
    NOSE,
    R_EAR,
    R_HIP,
    R_SHOULDER,
    PoseObs,
)

GROUPS = {
    "head": (INDEX["HeadYaw"], INDEX["HeadPitch"]),
    "L": tuple(INDEX[f"L{j}"] for j in ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll")),
    "R": tuple(INDEX[f"R{j}"] for j in ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll")),
    "hip": (INDEX["HipRoll"], INDEX["HipPitch"]),
}


@dataclass
class MapOptions:
    visibility_threshold: float = 0.5
    head_pitch_offset: float = 0.14  #: nose-ear line pitch (rad, down) when looking straight
    lean_gain: float = 1.0
    #: squared-residual above which the clipped IK solution is refined (0.01 ~ 6 deg)
    refine_above: float = 0.004
    #: landmarks further outside the picture than this fraction count as unseen
    frame_margin: float = 0.25


@dataclass
class Mapped:
    """One frame's mapping: angles (12), which joints were measured, limb directions."""

    angles: np.ndarray
    seen: np.ndarray  #: (12,) bool
    limbs: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)  #: side -> (upper, fore)


def _unit(v: np.ndarray) -> np.ndarray | None:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-6 and math.isfinite(n) else None


def torso_frame(p: np.ndarray, hips_seen: bool) -> np.ndarray | None:
    """3x3 rotation, columns = torso x (forward), y (left), z (up) in the facing frame.
    ``p`` is (33, 3) in the facing frame. z is the spine (mid-hip to mid-shoulder), or
    the camera's vertical when the hips are not seen; y is the shoulder line made
    perpendicular to it; x = y cross z."""
    line = p[L_SHOULDER] - p[R_SHOULDER]
    up = (p[L_SHOULDER] + p[R_SHOULDER]) / 2 - (p[L_HIP] + p[R_HIP]) / 2 if hips_seen else np.array([0.0, 0, 1])
    z = _unit(up)
    if z is None:
        return None
    y = _unit(line - np.dot(line, z) * z)
    if y is None:
        return None
    x = np.cross(y, z)
    return np.column_stack([x, y, z])


def limb_dirs(p: np.ndarray, rot: np.ndarray, side: str) -> tuple[np.ndarray, np.ndarray] | None:
    """Upper-arm and forearm unit vectors of the person's ``side`` arm, torso frame."""
    s, e, w = ARM[side]
    u = _unit(rot.T @ (p[e] - p[s]))
    f = _unit(rot.T @ (p[w] - p[e]))
    if u is None or f is None:
        return None
    return u, f


def _arm_cost(side: str, q: np.ndarray, u: np.ndarray, f: np.ndarray) -> tuple[float, np.ndarray]:
    p = arm_fk(side, *q)
    r = np.concatenate([p.upper_dir - u, p.fore_dir - f])
    return float(r @ r), r


def refine_arm(
    side: str, q0: tuple[float, ...] | np.ndarray, u: np.ndarray, f: np.ndarray, iters: int = 12, tol: float = 2e-4
) -> np.ndarray:
    """Damped Gauss-Newton on the 4 arm joints inside their limits, from the clipped IK
    solution: where a limit cuts the analytic solution (e.g. arms straight out, when
    the elbow yaw it wants is out of range), this finds the closest reachable pose."""
    idx = list(GROUPS[side])
    lo, hi = LOWER[idx], UPPER[idx]
    q = np.clip(np.array(q0, dtype=float), lo, hi)
    c, r = _arm_cost(side, q, u, f)
    lam, h = 1e-3, 1e-5
    for _ in range(iters):
        if c < tol:
            break
        jac = np.empty((6, 4))
        for k in range(4):
            dq = q.copy()
            dq[k] += h
            jac[:, k] = (_arm_cost(side, dq, u, f)[1] - r) / h
        for _ in range(4):
            step = np.linalg.solve(jac.T @ jac + lam * np.eye(4), -jac.T @ r)
            qn = np.clip(q + step, lo, hi)
            cn, rn = _arm_cost(side, qn, u, f)
            if cn < c:
                q, c, r, lam = qn, cn, rn, max(lam / 3, 1e-6)
                break
            lam *= 10
        else:
            break
    return q


def best_arm(
    side: str, u: np.ndarray, f: np.ndarray, hint: float | None, refine_above: float = 0.004
) -> tuple[float, ...]:
    """solve_arm with the tracking hint and with a mid-range hint (solve_arm wraps the
    elbow yaw next to its hint, which can land out of range and get clipped when the
    hint is far from the answer), the better one refined when a limit still bites."""
    cands: list[tuple[float, ...]] = [solve_arm(side, u, f, hint)]
    if hint is None or abs(hint) > 0.3:
        cands.append(solve_arm(side, u, f, 0.0))
    costs = [_arm_cost(side, np.array(c), u, f)[0] for c in cands]
    sol = cands[int(np.argmin(costs))]
    if min(costs) > refine_above:
        sol = tuple(float(v) for v in refine_arm(side, sol, u, f))
    return sol


def head_angles(p: np.ndarray, rot: np.ndarray, offset: float) -> tuple[float, float] | None:
    f = _unit(rot.T @ (p[NOSE] - (p[L_EAR] + p[R_EAR]) / 2))
    if f is None:
        return None
    yaw = math.atan2(f[1], f[0])
    pitch = math.atan2(-f[2], math.hypot(f[0], f[1])) - offset  # positive looks down
    return yaw, pitch


def lean_angles(rot: np.ndarray, gain: float) -> tuple[float, float]:
    """(HipRoll, HipPitch) from the torso's up axis in the facing frame: leaning
    forward is positive pitch, leaning to the robot's right is positive roll."""
    z = rot[:, 2]
    return gain * math.atan2(-z[1], z[2]), gain * math.atan2(z[0], z[2])


def map_pose(obs: PoseObs, opts: MapOptions, base: np.ndarray, yaw_hints: dict[str, float] | None = None) -> Mapped:
    """Map one observation; joints of unseen groups keep ``base`` and seen=False."""
    thr, mg = opts.visibility_threshold, opts.frame_margin
    angles = np.array(base, dtype=float, copy=True)
    seen = np.zeros(N_JOINTS, dtype=bool)
    p = obs.facing()
    shoulders_seen = obs.seen((L_SHOULDER, R_SHOULDER), thr, mg)
    hips_seen = obs.seen(HIPS, thr, mg)
    rot = torso_frame(p, hips_seen) if shoulders_seen else None
    out = Mapped(angles, seen)
    if rot is None:
        return out
    for side in ("L", "R"):
        if not obs.seen(ARM[side], thr, mg):
            continue
        dirs = limb_dirs(p, rot, side)
        if dirs is None:
            continue
        out.limbs[side] = dirs
        sol = best_arm(side, dirs[0], dirs[1], (yaw_hints or {}).get(side), opts.refine_above)
        for i, v in zip(GROUPS[side], sol):
            angles[i] = v
            seen[i] = True
    if obs.seen(HEAD, thr, mg):
        ha = head_angles(p, rot, opts.head_pitch_offset)
        if ha is not None:
            for i, v in zip(GROUPS["head"], ha):
                angles[i] = v
                seen[i] = True
    if hips_seen:
        for i, v in zip(GROUPS["hip"], lean_angles(rot, opts.lean_gain)):
            angles[i] = v
            seen[i] = True
    np.clip(angles, LOWER, UPPER, out=angles)
    return out


def person_limbs(obs: PoseObs, opts: MapOptions) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The person's limb directions (torso frame) for the arms that are seen."""
    thr, mg = opts.visibility_threshold, opts.frame_margin
    p = obs.facing()
    if not obs.seen((L_SHOULDER, R_SHOULDER), thr, mg):
        return {}
    rot = torso_frame(p, obs.seen(HIPS, thr, mg))
    if rot is None:
        return {}
    out = {}
    for side in ("L", "R"):
        if obs.seen(ARM[side], thr, mg):
            d = limb_dirs(p, rot, side)
            if d is not None:
                out[side] = d
    return out
