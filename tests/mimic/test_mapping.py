import math

import numpy as np
import pytest

from common.joints import INDEX, LOWER, REST_POSE, UPPER
from common.pepper import angle_between_deg, arms_fk
from services.mimic.fidelity import best_reachable
from services.mimic.landmarks import L_ELBOW, L_SHOULDER, L_WRIST, MP_TO_FACING, PoseObs
from services.mimic.mapping import MapOptions, map_pose
from tests.mimic.synth import DIRS, person

OPTS = MapOptions()


def fk_dirs(angles):
    fk = arms_fk(angles)
    return {s: (fk[s].upper_dir, fk[s].fore_dir) for s in "LR"}


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


CASES = {
    "arms down": (("down", "down"), ("down", "down")),
    "T-pose": (("out_L", "out_L"), ("out_R", "out_R")),
    "forward": (("forward", "forward"), ("forward", "forward")),
    "up": (("up", "up"), ("up", "up")),
    "elbow bent": (("down", "forward"), ("down", "forward")),
    "hand to chest": (("down", [0.3, -1, 0.2]), ("down", [0.3, 1, 0.2])),
}


REACHABLE = {"arms down", "forward", "up", "elbow bent"}


@pytest.mark.parametrize("name", sorted(CASES))
def test_fk_directions_follow_the_person(name):
    left, right = CASES[name]
    m = map_pose(person(left, right), OPTS, REST_POSE)
    assert m.seen.all()
    assert np.all(m.angles >= LOWER) and np.all(m.angles <= UPPER)
    got = fk_dirs(m.angles)
    for side, (u, f) in (("L", left), ("R", right)):
        want_u = unit(DIRS[u] if isinstance(u, str) else u)
        want_f = unit(DIRS[f] if isinstance(f, str) else f)
        eu = angle_between_deg(got[side][0], want_u)
        ef = angle_between_deg(got[side][1], want_f)
        bu, bf = best_reachable(side, want_u, want_f)
        assert eu + ef <= bu + bf + 2.0, (name, side, eu, ef, bu, bf)
        if name in REACHABLE:  # the upper arm's built-in ~5 deg offset is all that is left
            assert eu < 6.0 and ef < 6.0, (name, side, eu, ef)


def test_expected_joint_values():
    down = map_pose(person(), OPTS, REST_POSE).angles
    assert down[INDEX["LShoulderPitch"]] == pytest.approx(math.pi / 2, abs=0.1)
    assert down[INDEX["RShoulderPitch"]] == pytest.approx(math.pi / 2, abs=0.1)
    up = map_pose(person(("up", "up"), ("up", "up")), OPTS, REST_POSE).angles
    assert up[INDEX["LShoulderPitch"]] == pytest.approx(-math.pi / 2, abs=0.2)
    fwd = map_pose(person(("forward", "forward"), ("forward", "forward")), OPTS, REST_POSE).angles
    assert abs(fwd[INDEX["RShoulderPitch"]]) < 0.1
    bent = map_pose(person(("down", "forward"), ("down", "forward")), OPTS, REST_POSE).angles
    assert bent[INDEX["LElbowRoll"]] == pytest.approx(-math.pi / 2, abs=0.2)  # left negative when bent
    assert bent[INDEX["RElbowRoll"]] == pytest.approx(math.pi / 2, abs=0.2)
    t = map_pose(person(("out_L", "out_L"), ("out_R", "out_R")), OPTS, REST_POSE).angles
    assert t[INDEX["LShoulderRoll"]] > 1.3 and t[INDEX["RShoulderRoll"]] < -1.3


def test_persons_left_arm_drives_robots_left_arm():
    m = map_pose(person(left=("up", "up")), OPTS, REST_POSE)
    fk = arms_fk(m.angles)
    assert fk["L"].wrist[2] > 0.4  # robot's left hand is up
    assert fk["R"].wrist[2] < 0.0  # right hand stays down


def test_mediapipe_axes_directly():
    """Raw MediaPipe world coordinates: x image-right, y DOWN, z away from the camera.
    The person's left shoulder (landmark 11) is on the image right. Raise it up and
    forward (towards the camera): the robot's left arm goes forward and up."""
    base = person()
    world = base.world.copy()
    s = world[L_SHOULDER]
    assert s[0] > 0  # person's left is image right
    fwd_up = unit([0.0, -1.0, -1.0])  # up is -y, towards the camera is -z
    world[L_ELBOW] = s + 0.28 * fwd_up
    world[L_WRIST] = world[L_ELBOW] + 0.25 * fwd_up
    obs = PoseObs(world, base.image, base.visibility, 1000, 1000)
    m = map_pose(obs, OPTS, REST_POSE)
    u, f = fk_dirs(m.angles)["L"]
    assert angle_between_deg(u, unit([1, 0, 1])) < 6
    assert angle_between_deg(f, unit([1, 0, 1])) < 6
    assert m.angles[INDEX["LShoulderPitch"]] == pytest.approx(-math.pi / 4, abs=0.12)
    assert np.allclose(MP_TO_FACING @ MP_TO_FACING.T, np.eye(3)) and np.linalg.det(MP_TO_FACING) > 0


def test_head_and_hip():
    look_left = map_pose(person(nose=(0.08, 0.04, 0.0)), OPTS, REST_POSE).angles
    assert look_left[INDEX["HeadYaw"]] > 0.3  # HeadYaw positive turns to the robot's left
    straight = map_pose(person(), OPTS, REST_POSE).angles
    assert abs(straight[INDEX["HeadYaw"]]) < 0.05 and abs(straight[INDEX["HeadPitch"]]) < 0.05
    down = map_pose(person(nose=(0.07, 0.0, -0.05)), OPTS, REST_POSE).angles
    assert down[INDEX["HeadPitch"]] > 0.3  # positive pitch looks down
    fwd = map_pose(person(lean=(0.15, 0.0)), OPTS, REST_POSE).angles
    assert fwd[INDEX["HipPitch"]] == pytest.approx(math.atan2(0.15, 0.5), abs=0.02)
    right = map_pose(person(lean=(0.0, -0.1)), OPTS, REST_POSE).angles
    assert right[INDEX["HipRoll"]] == pytest.approx(math.atan2(0.1, 0.5), abs=0.02)
    # arms hanging straight down in the world are tilted forward relative to the leaning torso
    assert fwd[INDEX["LShoulderPitch"]] == pytest.approx(math.pi / 2 - math.atan2(0.15, 0.5), abs=0.05)


def test_unseen_groups_keep_base():
    obs = person(visibility=0.1)
    m = map_pose(obs, OPTS, REST_POSE)
    assert not m.seen.any()
    assert np.allclose(m.angles, REST_POSE)
    vis = np.ones(33)
    vis[L_WRIST] = 0.2
    obs2 = PoseObs(obs.world, obs.image, vis, 1000, 1000)
    m2 = map_pose(obs2, OPTS, REST_POSE)
    assert not m2.seen[INDEX["LElbowRoll"]] and m2.seen[INDEX["RElbowRoll"]] and m2.seen[INDEX["HeadYaw"]]


def test_bad_observation_rejected():
    with pytest.raises(ValueError):
        PoseObs(np.full((33, 3), np.nan), np.zeros((33, 3)), np.ones(33))
    with pytest.raises(ValueError):
        PoseObs(np.zeros((17, 3)), np.zeros((33, 3)), np.ones(33))
