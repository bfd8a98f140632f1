"""Retargeting: every shared BVH works; constructed poses land where expected on Pepper
(checked through common.pepper FK, not by comparing angles)."""

from __future__ import annotations

import glob
import json
from pathlib import Path

import numpy as np
import pytest

from common.joints import INDEX, VMAX, within_limits
from common.paths import shared_data
from common.pepper import angle_between_deg, arms_fk
from services.sgen.bvh import BVHError, parse_bvh, read_bvh
from services.sgen.retarget import RetargetOptions, retarget_motion
from tests.sgen.bvhgen import bvh_text

BVH_DIR = shared_data("bvh")
SHARED = sorted(glob.glob(str(BVH_DIR / "*.bvh")))
EXPECTED_SKELETON = {"cmu": "cmu", "bandai": "bandai", "trinity": "trinity"}

X, Y, Z = np.eye(3)  # BVH body frame: x left, y up, z forward


def to_pepper(d):
    """BVH body frame (x left, y up, z forward) -> Pepper torso (x forward, y left, z up)."""
    d = np.asarray(d, float)
    return np.array([d[2], d[0], d[1]])


POSES = {
    "tpose": {"Left": (X, X), "Right": (-X, -X)},
    "arms_down": {"Left": (-Y, -Y), "Right": (-Y, -Y)},
    "arms_forward": {"Left": (Z, Z), "Right": (Z, Z)},
    "arms_up": {"Left": (Y, Y), "Right": (Y, Y)},
    "elbow_bent": {"Left": (-Y, Z), "Right": (-Y, Z)},
    "mixed": {"Left": ((X - Y) / 2, Z), "Right": (Z, Z + Y)},
    "gesture": {"Left": (X / 2 - Y, Z - X / 2), "Right": (-X / 2 - Y, Z + X / 4 - Y / 4)},
}


@pytest.mark.skipif(not SHARED, reason="shared BVH folder not present")
@pytest.mark.parametrize("path", SHARED, ids=[Path(p).stem[:30] for p in SHARED])
def test_every_shared_bvh_retargets(path):
    motion = read_bvh(path)
    meta = json.loads((BVH_DIR / "bvh_skeletons.json").read_text())
    for name, m in meta.items():
        if name == Path(path).name:
            assert motion.n_frames == m["frames"] and len(motion.joints) == m["joints"]
    r = retarget_motion(motion, RetargetOptions(rate_hz=25))
    prefix = Path(path).name.split("_")[0]
    assert r.info["skeleton"] == EXPECTED_SKELETON[prefix]
    assert within_limits(r.angles)
    assert r.times[0] == 0 and abs(r.times[-1] - (motion.n_frames - 1) * motion.frame_time) < 1e-6
    v = np.abs(np.diff(r.angles, axis=0)) / np.diff(r.times)[:, None]
    assert np.all(v <= VMAX + 1e-6)
    assert np.ptp(r.angles[:, :10], axis=0).max() > 0.2  # the arms actually move


@pytest.mark.parametrize("rest,order,yaw", [("tpose", "XYZ", 0.0), ("down", "ZXY", 90.0), ("tpose", "ZYX", -35.0)])
@pytest.mark.parametrize("pose", list(POSES))
def test_constructed_poses_give_expected_limb_directions(pose, rest, order, yaw):
    text = bvh_text([POSES[pose]], rest=rest, order=order, root_yaw_deg=yaw)
    r = retarget_motion(parse_bvh(text), RetargetOptions(rate_hz=None))
    assert r.info["skeleton"] == "sg72"
    pts = arms_fk(r.angles[0])
    for side in ("Left", "Right"):
        up_d, fo_d = POSES[pose][side]
        p = pts[side[0]]
        assert angle_between_deg(p.upper_dir, to_pepper(up_d)) < 15, (side, "upper")
        assert angle_between_deg(p.fore_dir, to_pepper(fo_d)) < 15, (side, "fore")


def test_head_yaw_and_lean():
    text = bvh_text(
        [{"head_yaw": 30.0}, {"lean_deg": 15.0}, {"head_yaw": -20.0, "lean_deg": -10.0}, {"head_pitch": 20.0}],
        root_yaw_deg=60.0,
        frame_time=1.0,
    )
    a = retarget_motion(parse_bvh(text), RetargetOptions(rate_hz=None)).angles
    assert abs(a[0, INDEX["HeadYaw"]] - np.radians(30)) < 0.05  # turned to the left
    assert abs(a[1, INDEX["HipPitch"]] - np.radians(15)) < 0.05  # leaning forward
    assert abs(a[1, INDEX["HeadYaw"]]) < 0.05 and abs(a[0, INDEX["HipPitch"]]) < 0.05
    assert abs(a[2, INDEX["HeadYaw"]] + np.radians(20)) < 0.05
    assert abs(a[2, INDEX["HipPitch"]] + np.radians(10)) < 0.05
    assert abs(a[3, INDEX["HeadPitch"]] - np.radians(20)) < 0.05  # looking down
    assert abs(a[3, INDEX["HeadYaw"]]) < 0.05


def test_every_n_keeps_true_times():
    motion = parse_bvh(bvh_text([POSES["tpose"], POSES["arms_down"]] * 30))  # 60 frames at 60 fps
    r = retarget_motion(motion, RetargetOptions(every=12))
    assert np.allclose(r.times, np.array([0, 12, 24, 36, 48, 59]) / 60, atol=1e-4)


def test_skeleton_choice_and_errors(tmp_path):
    motion = parse_bvh(bvh_text([POSES["tpose"]]))
    assert retarget_motion(motion, RetargetOptions(skeleton="generic", rate_hz=None)).info["skeleton"] == "generic"
    with pytest.raises(BVHError, match="not in the file"):
        retarget_motion(motion, RetargetOptions(skeleton="bandai"))
    with pytest.raises(BVHError, match="unknown skeleton"):
        retarget_motion(motion, RetargetOptions(skeleton="nao"))
    table = tmp_path / "rig.json"
    table.write_text(
        json.dumps(
            {
                "hips": "Hips",
                "chest": "Spine1",
                "neck": "Neck1",
                "head": "Head",
                "l_arm": "LeftArm",
                "l_forearm": "LeftForeArm",
                "l_hand": "LeftHand",
                "r_arm": "RightArm",
                "r_forearm": "RightForeArm",
                "r_hand": "RightHand",
            }
        )
    )
    assert retarget_motion(motion, RetargetOptions(skeleton=str(table), rate_hz=None)).info["skeleton"] == "rig.json"


@pytest.mark.parametrize(
    "text,match",
    [
        ("", "HIERARCHY"),
        ("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0\n", "OFFSET needs 3"),
        (
            "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Wrotation\n}\nMOTION\n",
            "unknown channel",
        ),
        ("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\n", "no MOTION"),
        (
            "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\n"
            "Frames: 2\nFrame Time: 0.1\n1 2 3\n",
            "only 1 rows",
        ),
        (
            "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\n"
            "Frames: 1\nFrame Time: 0.1\n1 2\n",
            "2 values",
        ),
        (
            "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\n"
            "Frames: 1\nFrame Time: 0.1\n1 nan 2\n",
            "NaN",
        ),
    ],
)
def test_malformed_bvh_rejected(text, match):
    with pytest.raises(BVHError, match=match):
        parse_bvh(text)
