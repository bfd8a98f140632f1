"""The stick figure: FK points projected front and side."""

import numpy as np
import pytest

from apps.console.figure import figure, figure_points, project
from common.joints import INDEX, REST_POSE


def test_rest_pose_left_arm_on_the_viewers_right_and_hanging():
    f = figure(REST_POSE)
    front = f["front"]
    assert front["Larm"][2][0] > 0 > front["Rarm"][2][0]  # wrists: left arm on the viewer's right
    assert front["Larm"][2][1] < front["Larm"][0][1]  # the wrist hangs below the shoulder


def test_arm_raised_forward_shows_in_the_side_view():
    a = REST_POSE.copy()
    a[INDEX["RShoulderPitch"]] = 0.0  # arm straight forward
    side = figure(a)["side"]
    shoulder, _elbow, wrist = side["Rarm"]
    assert wrist[0] - shoulder[0] > 0.25  # forward, to the right of the side view
    assert abs(wrist[1] - shoulder[1]) < 0.1


def test_hip_pitch_leans_the_torso_forward_and_head_yaw_turns_the_nose():
    a = REST_POSE.copy()
    a[INDEX["HipPitch"]] = 0.5
    upright = figure_points(REST_POSE)["spine"][2]
    leaning = figure_points(a)["spine"][2]
    assert leaning[0] > upright[0] + 0.1 and leaning[2] < upright[2]
    b = REST_POSE.copy()
    b[INDEX["HeadYaw"]] = 1.0  # to the robot's left
    nose = figure_points(b)["nose"]
    assert nose[1][1] > nose[0][1] + 0.05


@pytest.mark.parametrize("bad", [np.zeros(11), np.full(12, np.nan)])
def test_bad_pose_is_refused(bad):
    with pytest.raises(ValueError):
        figure_points(bad)


def test_unknown_view_is_refused():
    with pytest.raises(ValueError, match="front"):
        project(figure_points(REST_POSE), "top")
