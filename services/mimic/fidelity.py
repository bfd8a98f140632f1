"""How faithfully the robot reproduces the person: limb-direction error in degrees.

For each frame and limb (L/R upper arm, L/R forearm), the robot's limb direction
from common.pepper's forward kinematics is compared with the person's (torso frame).
Next to it: the best any pose inside Pepper's joint ranges can do for that frame
(a bounded damped Gauss-Newton search on the 4 arm joints from the IK solutions and
a few seeds), so the mapping's error is separated from what the robot cannot reach.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from common.joints import INDEX, LOWER, UPPER
from common.pepper import angle_between_deg, arm_fk, arms_fk
from common.pepper_ik import solve_arm
from services.mimic.mapping import best_arm, refine_arm

LIMBS = ("L_upper", "L_fore", "R_upper", "R_fore")
_ARM_JOINTS = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll")


def limb_errors(angles: np.ndarray, limbs: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, float]:
    """Degrees per limb between FK(angles) and the person's directions (seen arms only)."""
    fk = arms_fk(angles)
    out = {}
    for side, (u, f) in limbs.items():
        out[f"{side}_upper"] = angle_between_deg(fk[side].upper_dir, u)
        out[f"{side}_fore"] = angle_between_deg(fk[side].fore_dir, f)
    return out


#: extra starting poses (pitch, roll, yaw, elbow roll for the left arm; mirrored for
#: the right) so the local search also explores the other branches of the chain
_SEEDS = (
    (0.0, 0.3, -1.5, -0.5),
    (1.5, 0.2, -1.2, -1.0),
    (-1.2, 0.5, -0.5, -0.8),
    (0.5, 1.2, 0.5, -1.2),
    (1.0, 0.05, 1.5, -1.3),
    (-0.5, 0.8, -2.0, -0.3),
)


def best_reachable(side: str, u: np.ndarray, f: np.ndarray) -> tuple[float, float]:
    """(upper, fore) error in degrees of the best in-limit arm pose found for (u, f):
    a bounded damped Gauss-Newton search from the IK solutions and a few seeds."""
    idx = [INDEX[side + j] for j in _ARM_JOINTS]
    lo, hi = LOWER[idx], UPPER[idx]
    m = np.array([1.0, 1.0, 1.0, 1.0]) if side == "L" else np.array([1.0, -1.0, -1.0, -1.0])
    starts = [np.array(solve_arm(side, u, f)), np.array(best_arm(side, u, f, None))]
    starts += [np.clip(np.array(q) * m, lo, hi) for q in _SEEDS]
    best = None
    for q0 in starts:
        for q in (q0, refine_arm(side, q0, u, f, iters=20, tol=1e-8)):
            p = arm_fk(side, *q)
            eu, ef = angle_between_deg(p.upper_dir, u), angle_between_deg(p.fore_dir, f)
            if best is None or eu + ef < best[0] + best[1]:
                best = (eu, ef)
    assert best is not None
    return best


def summarize(per_frame: list[dict[str, float]]) -> dict[str, Any]:
    """mean, p90 over all limb errors, plus per-limb means and counts."""
    allv = [v for d in per_frame for v in d.values()]
    if not allv:
        return {"mean": None, "p90": None, "per_limb": {}, "samples": 0}
    per = {}
    for limb in LIMBS:
        vals = [d[limb] for d in per_frame if limb in d]
        if vals:
            per[limb] = {
                "mean": round(float(np.mean(vals)), 2),
                "p90": round(float(np.percentile(vals, 90)), 2),
                "n": len(vals),
            }
    return {
        "mean": round(float(np.mean(allv)), 2),
        "p90": round(float(np.percentile(allv, 90)), 2),
        "per_limb": per,
        "samples": len(allv),
    }


def best_errors(limbs: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, float]:
    out = {}
    for side, (u, f) in limbs.items():
        eu, ef = best_reachable(side, u, f)
        out[f"{side}_upper"], out[f"{side}_fore"] = eu, ef
    return out
