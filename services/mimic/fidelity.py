"""How faithfully the robot reproduces the person: limb-direction error in degrees.

For each frame and limb (L/R upper arm, L/R forearm), the robot's limb direction
from common.pepper's forward kinematics is compared with the person's (torso frame).
Next to it: the best any pose inside Pepper's joint ranges can do for that frame
(a bounded least-squares search on the 4 arm joints, started from the clipped IK
solution), so the mapping's error is separated from what the robot cannot reach.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from common.joints import INDEX, LOWER, UPPER
from common.pepper import angle_between_deg, arm_fk, arms_fk
from common.pepper_ik import solve_arm
from services.mimic.mapping import best_arm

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


def best_reachable(side: str, u: np.ndarray, f: np.ndarray) -> tuple[float, float]:
    """(upper, fore) error in degrees of the best in-limit arm pose for (u, f)."""
    from scipy.optimize import minimize

    idx = [INDEX[side + j] for j in _ARM_JOINTS]
    bounds = list(zip(LOWER[idx], UPPER[idx]))

    def cost(q: np.ndarray) -> float:
        p = arm_fk(side, *q)
        return (1 - float(np.dot(p.upper_dir, u))) + (1 - float(np.dot(p.fore_dir, f)))

    starts = [np.array(solve_arm(side, u, f)), np.array(best_arm(side, u, f, None))]
    m = 1.0 if side == "L" else -1.0
    starts.append(np.clip(np.array([0.0, m * 0.3, -m * 1.5, -m * 0.5]), LOWER[idx], UPPER[idx]))
    best = None
    for q0 in starts:
        r = minimize(cost, q0, method="L-BFGS-B", bounds=bounds)
        q = r.x if r.fun <= cost(q0) else q0
        c = cost(q)
        if best is None or c < best[0]:
            best = (c, q)
    p = arm_fk(side, *best[1])
    return angle_between_deg(p.upper_dir, u), angle_between_deg(p.fore_dir, f)


def summarize(per_frame: list[dict[str, float]]) -> dict[str, Any]:
    """mean, p90 over all limb errors, plus per-limb means and counts."""
    allv = [v for d in per_frame for v in d.values()]
    if not allv:
        return {"mean": None, "p90": None, "per_limb": {}, "samples": 0}
    per = {}
    for limb in LIMBS:
        vals = [d[limb] for d in per_frame if limb in d]
        if vals:
            per[limb] = {"mean": round(float(np.mean(vals)), 2), "p90": round(float(np.percentile(vals, 90)), 2),
                         "n": len(vals)}
    return {"mean": round(float(np.mean(allv)), 2), "p90": round(float(np.percentile(allv, 90)), 2),
            "per_limb": per, "samples": len(allv)}


def best_errors(limbs: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, float]:
    out = {}
    for side, (u, f) in limbs.items():
        eu, ef = best_reachable(side, u, f)
        out[f"{side}_upper"], out[f"{side}_fore"] = eu, ef
    return out
