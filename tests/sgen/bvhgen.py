"""Build small BVH texts for tests: a humanoid with a chosen rest pose and channel
order, posed by giving world-space limb directions (BVH frame: x left, y up, z forward
of the unrotated body)."""

from __future__ import annotations

import warnings

import numpy as np
from scipy.spatial.transform import Rotation

# (name, parent, offset in the body frame); the arms' offsets are set by the rest pose
SPINE = [
    ("Hips", None, (0, 0, 0)),
    ("Spine", "Hips", (0, 10, 0)),
    ("Spine1", "Spine", (0, 10, 0)),
    ("Spine2", "Spine1", (0, 10, 0)),
    ("Neck", "Spine2", (0, 10, 0)),
    ("Neck1", "Neck", (0, 5, 0)),
    ("Head", "Neck1", (0, 5, 0)),
]
REST_DIRS = {"tpose": {"Left": (1, 0, 0), "Right": (-1, 0, 0)}, "down": {"Left": (0, -1, 0), "Right": (0, -1, 0)}}


def _align(a, b) -> Rotation:
    a, b = np.asarray(a, float), np.asarray(b, float)
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    axis = np.cross(a, b)
    s, c = np.linalg.norm(axis), float(np.dot(a, b))
    if s < 1e-9:
        if c > 0:
            return Rotation.identity()
        perp = np.cross(a, [0, 0, 1.0]) if abs(a[2]) < 0.9 else np.cross(a, [1.0, 0, 0])
        return Rotation.from_rotvec(np.pi * perp / np.linalg.norm(perp))
    return Rotation.from_rotvec(axis / s * np.arctan2(s, c))


def skeleton(rest: str = "tpose"):
    joints = list(SPINE)
    for side, sx in (("Left", 1), ("Right", -1)):
        d = np.array(REST_DIRS[rest][side], float)
        joints += [
            (f"{side}Shoulder", "Spine2", (3 * sx, 8, 0)),
            (f"{side}Arm", f"{side}Shoulder", (12 * sx, 0, 0)),
            (f"{side}ForeArm", f"{side}Arm", tuple(28 * d)),
            (f"{side}Hand", f"{side}ForeArm", tuple(25 * d)),
        ]
    return joints


def bvh_text(
    poses: list[dict], rest: str = "tpose", order: str = "XYZ", root_yaw_deg: float = 0.0, frame_time: float = 1 / 60
) -> str:
    """``poses``: per frame {"Left": (upper_dir, fore_dir), "Right": ..., "head_yaw": deg,
    "head_pitch": deg (+: down), "lean_deg": deg (+: forward)}; directions in the body
    frame (x left, y up, z forward)."""
    joints = skeleton(rest)
    names = [j[0] for j in joints]
    children = {n: [j[0] for j in joints if j[1] == n] for n in names}
    off = {j[0]: j[2] for j in joints}
    chans = [f"{a}rotation" for a in order]
    out = ["HIERARCHY"]

    def emit(name, depth):
        pad = "  " * depth
        out.append(f"{pad}{'ROOT' if depth == 0 else 'JOINT'} {name}")
        out.append(f"{pad}{{")
        out.append(f"{pad}  OFFSET {' '.join(f'{v:g}' for v in off[name])}")
        extra = "Xposition Yposition Zposition " if depth == 0 else ""
        out.append(f"{pad}  CHANNELS {6 if depth == 0 else 3} {extra}{' '.join(chans)}")
        for c in children[name]:
            emit(c, depth + 1)
        if not children[name]:
            out.extend([f"{pad}  End Site", f"{pad}  {{", f"{pad}    OFFSET 0 5 0", f"{pad}  }}"])
        out.append(f"{pad}}}")

    emit("Hips", 0)
    out += ["MOTION", f"Frames: {len(poses)}", f"Frame Time: {frame_time:.6f}"]
    root = Rotation.from_euler("y", root_yaw_deg, degrees=True)
    for pose in poses:
        glob = {}
        lean = Rotation.from_euler("x", pose.get("lean_deg", 0.0), degrees=True)
        for n in names:  # the lean is in the root: the whole trunk tilts
            glob[n] = root * lean
        glob["Head"] = glob["Spine"] * Rotation.from_euler(
            "yx", [pose.get("head_yaw", 0.0), pose.get("head_pitch", 0.0)], degrees=True
        )
        for side in ("Left", "Right"):
            rest_d = REST_DIRS[rest][side]
            up_d, fo_d = pose.get(side, (rest_d, rest_d))
            glob[f"{side}Arm"] = glob["Spine"] * _align(rest_d, up_d)
            glob[f"{side}ForeArm"] = glob["Spine"] * _align(rest_d, fo_d)
            glob[f"{side}Hand"] = glob[f"{side}ForeArm"]
        row = [0.0, 90.0, 0.0]
        for n in _order(names, children):
            j = dict((a[0], a) for a in joints)[n]
            parent = j[1]
            local = glob[n] if parent is None else glob[parent].inv() * glob[n]
            with warnings.catch_warnings():  # gimbal lock: the angles still give the rotation
                warnings.simplefilter("ignore")
                row += list(local.as_euler(order, degrees=True))
        out.append(" ".join(f"{v:.6f}" for v in row))
    return "\n".join(out) + "\n"


def _order(names, children):
    seq = []

    def walk(n):
        seq.append(n)
        for c in children[n]:
            walk(c)

    walk("Hips")
    return seq
