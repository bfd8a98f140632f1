"""Real MediaPipe on the shared clips (slow: a model load and ~100 frames)."""

import json

import numpy as np
import pytest

from common.joints import INDEX, REST_POSE, within_limits
from common.pepper import arms_fk
from services.mimic.config import Settings
from services.mimic.pipeline import Mimic
from tests.mimic.conftest import SITTING, need

pytestmark = pytest.mark.slow


def test_landmarks_match_mediapipes_own_expectations(estimator_factory):
    import cv2

    path = need(SITTING)
    rgb = cv2.cvtColor(cv2.imread(str(path)), cv2.COLOR_BGR2RGB)
    expected = json.loads(path.with_name("sitting_woman_expected_landmarks.json").read_text())
    want = np.array(expected["results"]["poseLandmarkerFullResults"])[:, :2]
    obs = estimator_factory().process(rgb)
    assert obs is not None and obs.width == rgb.shape[1]
    err = np.abs(obs.image[:, :2] - want)
    assert np.median(err) < 0.01 and err[:17].max() < 0.03 and err.max() < 0.06, err.max()


def test_raised_right_arm_goes_up_on_the_robots_right_arm(raise_frames, estimator_factory):
    """The woman raises her RIGHT arm towards the camera: through FK, the robot's RIGHT
    hand rises and its right shoulder pitch goes from hanging towards forward/up,
    while the left arm (out of the picture) stays at neutral."""
    s = Settings()
    est = estimator_factory()
    mimic = Mimic("world-3d", s.neutral_pose(), s.map_options(), s.track_options())
    steps = [mimic.step(i / 25.0, est.process(rgb)) for i, rgb in enumerate(raise_frames)]
    assert all(st.person for st in steps)
    angles = np.stack([st.angles for st in steps])
    assert within_limits(angles)
    start, end = angles[:10].mean(axis=0), angles[-20:].mean(axis=0)
    wrist = np.array([arms_fk(a)["R"].wrist for a in angles])
    assert wrist[-20:, 2].mean() > wrist[:10, 2].mean() + 0.12  # right hand up by > 12 cm
    assert end[INDEX["RShoulderPitch"]] < start[INDEX["RShoulderPitch"]] - 0.7
    assert np.allclose(
        end[[INDEX[f"L{j}"] for j in ("ShoulderPitch", "ElbowRoll")]],
        REST_POSE[[INDEX["LShoulderPitch"], INDEX["LElbowRoll"]]],
        atol=0.15,
    )
    # nothing jumps: per-frame change bounded by the speed limit
    from common.joints import VMAX

    assert np.all(np.abs(np.diff(angles, axis=0)) <= s.speed_fraction * VMAX / 25.0 + 1e-6)
    # the right arm is measured on most of the late frames
    assert sum("R" in st.limbs for st in steps[-40:]) >= 20
