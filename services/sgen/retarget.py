"""BVH motion -> Pepper's 12 joints, for any humanoid skeleton (pure numpy).

Each frame's joint rotations are composed down the hierarchy (services.sgen.bvh)
to world-space positions. A torso frame is built from the source skeleton itself
(z: hips -> neck, y: right shoulder -> left shoulder, x = y x z, forward), the
upper-arm and forearm directions are expressed in it and Pepper's arm angles are
solved on Pepper's own chain (common.pepper_ik.solve_arm), so the source's rest
pose never matters. Head yaw/pitch come from the head's rotation relative to the
chest; hip roll/pitch from the lean of the torso against the world vertical.
Then: clamp to the limits, resample (``rate_hz``) or keep every Nth frame (the
paper's N = 12 at 60 Hz), and limit velocity to VMAX.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import minimize

from common.joints import INDEX, LOWER, N_JOINTS, REST_POSE, UPPER
from common.pepper import arm_fk
from common.pepper_ik import solve_arm
from services.sgen.bvh import BVHError, Motion
from services.sgen.shaping import finish, moving_average, resample
from services.sgen.skeletons import resolve_skeleton

log = logging.getLogger(__name__)

#: refine an arm solution whose limbs miss the source directions by more than this (each)
REFINE_DEG = 6.0
#: ... and whose upper arm is within ~30 degrees of the shoulder-pitch axis (torso y)
SINGULAR_COS = 0.85
UP_AXES = {"x": np.array([1.0, 0, 0]), "y": np.array([0, 1.0, 0]), "z": np.array([0, 0, 1.0])}


@dataclass(frozen=True)
class RetargetOptions:
    skeleton: str = "auto"  #: auto, a table name of services.sgen.skeletons, or a .json table
    up_axis: str = "y"  #: the world's vertical in the file (BVH convention: y)
    rate_hz: float | None = 25.0  #: resample to this rate (None: keep the source frames)
    every: int | None = None  #: keep every Nth source frame (+ the last), true times; overrides rate_hz
    head: bool = True
    hips: bool = True
    hip_gain: float = 1.0  #: scale of the source's torso lean


@dataclass
class Retargeted:
    times: np.ndarray  #: (n,) seconds from the clip's start
    angles: np.ndarray  #: (n, 12)
    info: dict[str, Any] = field(default_factory=dict)


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n < 1e-9, 1.0, n)


def torso_frames(pos: np.ndarray, roles: dict[str, int]) -> np.ndarray:
    """(F, 3, 3) rotation whose columns are the torso's forward, left, up in world."""
    up = _unit(pos[:, roles["neck"]] - pos[:, roles["hips"]])
    left = pos[:, roles["l_arm"]] - pos[:, roles["r_arm"]]
    left = _unit(left - np.sum(left * up, axis=1, keepdims=True) * up)
    fwd = np.cross(left, up)
    return np.stack([fwd, left, up], axis=2)


def _to_torso(t: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.einsum("fji,fj->fi", t, v)


def head_angles(rots: np.ndarray, t: np.ndarray, roles: dict[str, int]) -> tuple[np.ndarray, np.ndarray]:
    """HeadYaw, HeadPitch: the torso's forward carried by the chest -> head rotation
    (the rig's zero pose has the head in line with the chest), in torso coordinates."""
    r_chest, r_head = rots[:, roles["chest"]], rots[:, roles["head"]]
    local = np.einsum("fji,fj->fi", r_chest, t[:, :, 0])  # torso forward in chest coordinates
    h = _to_torso(t, np.einsum("fij,fj->fi", r_head, local))
    yaw = np.arctan2(h[:, 1], h[:, 0])
    pitch = np.arctan2(-h[:, 2], np.hypot(h[:, 0], h[:, 1]))  # positive: looking down
    return yaw, pitch


def hip_angles(t: np.ndarray, up_axis: str) -> tuple[np.ndarray, np.ndarray]:
    """HipRoll, HipPitch from the torso's lean against the world vertical."""
    vert = UP_AXES[up_axis]
    up, fwd = t[:, :, 2], t[:, :, 0]
    fwd_h = _unit(fwd - (fwd @ vert)[:, None] * vert)
    left_h = np.cross(vert, fwd_h)
    c = up @ vert
    pitch = np.arctan2(np.sum(up * fwd_h, axis=1), c)  # positive: leaning forward
    roll = -np.arctan2(np.sum(up * left_h, axis=1), c)  # positive: leaning to the right
    return roll, pitch


def _arm_error(side: str, sol: np.ndarray, u: np.ndarray, f: np.ndarray) -> float:
    """1 - cos of the upper-arm error plus 1 - cos of the forearm error."""
    p = arm_fk(side, *sol)
    return float(2.0 - p.upper_dir @ u - p.fore_dir @ f)


def refine_arm(side: str, sol: tuple[float, ...], u: np.ndarray, f: np.ndarray, cols: list[int]) -> tuple[float, ...]:
    """Bounded local search from ``sol`` and from the other shoulder-pitch choices.

    solve_arm's closed form is exact away from the shoulder-pitch axis, but with the
    upper arm along it (a T-pose) the pitch is undetermined and the closed form's
    pick may leave the elbow yaw at its stop; this finds the pitch that serves the
    forearm too. Only used near that axis when the closed form misses by more than
    REFINE_DEG (a few ms per solution)."""
    u, f = u / np.linalg.norm(u), f / max(np.linalg.norm(f), 1e-9)
    bounds = list(zip(LOWER[cols], UPPER[cols]))
    best = (_arm_error(side, np.asarray(sol), u, f), tuple(sol))
    m = 1.0 if side == "L" else -1.0
    for start in (sol, (0.0, sol[1], m * np.pi / 2, sol[3]), (0.0, sol[1], -m * np.pi / 2, sol[3])):
        res = minimize(
            lambda x: _arm_error(side, x, u, f),
            np.clip(start, LOWER[cols], UPPER[cols]),
            method="L-BFGS-B",
            bounds=bounds,
        )
        if res.fun < best[0] - 1e-9:
            best = (float(res.fun), tuple(float(v) for v in res.x))
    return best[1]


def arm_angles(upper: dict[str, np.ndarray], fore: dict[str, np.ndarray]) -> tuple[np.ndarray, int]:
    """(F, 12) with both arms solved frame by frame (elbow yaw hint: the last
    frame's), and how many arm solutions needed the local refinement."""
    n = len(next(iter(upper.values())))
    out = np.tile(REST_POSE, (n, 1))
    refined = 0
    limit = 2.0 * (1.0 - np.cos(np.radians(REFINE_DEG)))
    for side in ("L", "R"):
        hint = None
        cols = [INDEX[f"{side}{j}"] for j in ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll")]
        for k in range(n):
            u, f = upper[side][k], fore[side][k]
            sol: tuple[float, ...] = solve_arm(side, u, f, hint)
            near_axis = abs(u[1]) > SINGULAR_COS * np.linalg.norm(u)
            if (
                near_axis
                and np.linalg.norm(f) > 1e-9
                and _arm_error(side, np.asarray(sol), u / np.linalg.norm(u), f / np.linalg.norm(f)) > limit
            ):
                sol = refine_arm(side, sol, u, f, cols)
                refined += 1
            out[k, cols] = sol
            hint = sol[2]
    return out, refined


def retarget_motion(motion: Motion, opts: RetargetOptions = RetargetOptions()) -> Retargeted:
    """Retarget a parsed BVH to Pepper (raises BVHError for an unusable skeleton)."""
    if opts.up_axis not in UP_AXES:
        raise BVHError(f"up axis {opts.up_axis!r}; accepted: {', '.join(UP_AXES)}")
    if opts.every is not None and opts.every < 1:
        raise BVHError("--every must be >= 1")
    if opts.rate_hz is not None and not (0 < opts.rate_hz <= 1000):
        raise BVHError("--rate must be in (0, 1000] Hz")
    name, roles = resolve_skeleton(motion, opts.skeleton)
    rots, pos = motion.fk()
    t = torso_frames(pos, roles)
    upper, fore = {}, {}
    for side, p in (("L", "l"), ("R", "r")):
        upper[side] = _to_torso(t, pos[:, roles[f"{p}_forearm"]] - pos[:, roles[f"{p}_arm"]])
        fore[side] = _to_torso(t, pos[:, roles[f"{p}_hand"]] - pos[:, roles[f"{p}_forearm"]])
        if np.any(np.linalg.norm(upper[side], axis=1) < 1e-9):
            raise BVHError(f"skeleton {name!r}: the {side} upper arm has zero length")
    angles, refined = arm_angles(upper, fore)
    if opts.head:
        angles[:, INDEX["HeadYaw"]], angles[:, INDEX["HeadPitch"]] = head_angles(rots, t, roles)
    if opts.hips:
        roll, pitch = hip_angles(t, opts.up_axis)
        angles[:, INDEX["HipRoll"]], angles[:, INDEX["HipPitch"]] = opts.hip_gain * roll, opts.hip_gain * pitch
    src_times = np.arange(motion.n_frames) * motion.frame_time
    if opts.every is not None:
        idx = np.arange(0, motion.n_frames, opts.every)
        if idx[-1] != motion.n_frames - 1:
            idx = np.append(idx, motion.n_frames - 1)
        times, out = src_times[idx], angles[idx]
    elif opts.rate_hz is not None and motion.n_frames > 1:
        width = int(round(motion.fps / opts.rate_hz))
        smooth = moving_average(angles, width) if width > 1 else angles
        times = np.arange(0.0, src_times[-1] + 1e-9, 1.0 / opts.rate_hz)
        if src_times[-1] - times[-1] > 1e-6:
            times = np.append(times, src_times[-1])
        out = resample(src_times, smooth, times)
    else:
        times, out = src_times, angles
    out, limited = finish(times, out)
    assert out.shape == (len(times), N_JOINTS)
    info = {
        "skeleton": name,
        "source_fps": round(motion.fps, 3),
        "source_frames": motion.n_frames,
        "rate_hz": None if opts.every else opts.rate_hz,
        "every": opts.every,
        "velocity_limited_frames": limited,
        "refined_arm_solutions": refined,
    }
    log.debug("retargeted %d frames (%s) to %d", motion.n_frames, name, len(times))
    return Retargeted(times, out, info)
