import math

import numpy as np
import pytest

from common.joints import INDEX, LOWER, UPPER
from common.pepper import angle_between_deg, arm_fk
from common.pepper_ik import solve_arm, solve_arms

ARM = ("ShoulderPitch", "ShoulderRoll", "ElbowYaw", "ElbowRoll")


@pytest.mark.parametrize("side", ["L", "R"])
def test_round_trip_of_reachable_poses(side):
    rng = np.random.default_rng(1)
    idx = [INDEX[side + j] for j in ARM]
    worst = 0.0
    for _ in range(500):
        a = rng.uniform(LOWER[idx], UPPER[idx])
        p = arm_fk(side, *a)
        q = arm_fk(side, *solve_arm(side, p.upper_dir, p.fore_dir, yaw_hint=a[2]))
        worst = max(worst, angle_between_deg(p.upper_dir, q.upper_dir), angle_between_deg(p.fore_dir, q.fore_dir))
    assert worst < 3.0


@pytest.mark.parametrize(
    "name,upper,fore",
    [
        ("arms down", (0, 0, -1), (0, 0, -1)),
        ("arm forward", (1, 0, 0), (1, 0, 0)),
        ("arm up", (0, 0, 1), (0, 0, 1)),
        ("forearm up from a forward upper arm", (1, 0, 0), (0, 0, 1)),
    ],
)
def test_named_poses_point_where_asked(name, upper, fore):
    for side in ("L", "R"):
        sol = solve_arm(side, np.array(upper, float), np.array(fore, float))
        pts = arm_fk(side, *sol)
        assert angle_between_deg(pts.upper_dir, np.array(upper, float)) < 8, name
        assert angle_between_deg(pts.fore_dir, np.array(fore, float)) < 12, name


def test_unreachable_direction_is_clipped_into_limits():
    # left upper arm pointing to the robot's right (across the body) cannot be reached
    sol = solve_arm("L", np.array([0.0, -1.0, 0.0]), np.array([0.0, -1.0, 0.0]))
    idx = [INDEX["L" + j] for j in ARM]
    assert np.all(np.array(sol) >= LOWER[idx] - 1e-9) and np.all(np.array(sol) <= UPPER[idx] + 1e-9)


def test_zero_upper_arm_is_an_error_and_missing_forearm_relaxes_elbow():
    with pytest.raises(ValueError):
        solve_arm("L", np.zeros(3), np.ones(3))
    sp, sr, ey, er = solve_arm("L", np.array([0, 0, -1.0]), np.zeros(3))
    assert abs(sp - math.pi / 2) < 0.1 and er == pytest.approx(UPPER[INDEX["LElbowRoll"]])


def test_solve_arms_keeps_other_joints():
    base = np.full(12, 0.1)
    out = solve_arms({"L": (np.array([0, 0, -1.0]), np.array([0, 0, -1.0]))}, base)
    assert out[INDEX["HeadYaw"]] == 0.1 and out[INDEX["RShoulderPitch"]] == 0.1
    assert out[INDEX["LShoulderPitch"]] == pytest.approx(math.pi / 2, abs=0.1)


def test_t_pose_forearm_is_reached_although_pitch_is_free():
    # upper arm straight out to the side: shoulder pitch no longer moves it, the forearm decides
    for side, y in (("L", 1.0), ("R", -1.0)):
        for fore in ((0, y, 0), (1, 0, 0), (0, 0, 1)):
            sol = solve_arm(side, np.array([0.0, y, 0.0]), np.array(fore, float))
            pts = arm_fk(side, *sol)
            assert angle_between_deg(pts.upper_dir, np.array([0.0, y, 0.0])) < 12
            assert angle_between_deg(pts.fore_dir, np.array(fore, float)) < 12, (side, fore)
