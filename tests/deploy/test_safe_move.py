"""What is left of the 1 s after a cut, once the lease has passed: the arbiter's move
to the safe pose, from wherever a gesture has the arm (pure, a simulated clock)."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest

from common.codec import decode
from common.joints import INDEX, REST_POSE
from common.messages import Trajectory
from common.recording import read
from tests.deploy.cutrig import FORWARD, SAFE, hold_pose, safe_move

RECORDING = Path(__file__).resolve().parents[1] / "recordings" / "labels_trajectories.mcap"


@pytest.fixture(autouse=True)
def _quiet():
    logging.disable(logging.WARNING)  # a warning per simulated loss
    yield
    logging.disable(logging.NOTSET)


def test_from_every_point_of_recorded_gestures_the_safe_pose_is_reached_fast_and_not_overshot():
    gestures = [decode(m.payload, Trajectory) for m in read(RECORDING) if "trajectory" in m.key]
    assert {g.source for g in gestures} == {"mimic", "sgen"}
    res = [r for g in gestures for t in np.arange(0.2, float(g.times[-1]), 0.2) if (r := safe_move(g, t))]
    assert len(res) > 50 and max(r["distance_rad"] for r in res) > 1.0  # arms well away from it
    assert max(r["reached_s"] for r in res) <= 0.6
    assert max(r["overshoot_rad"] for r in res) <= 0.02


def test_a_held_out_arm_goes_straight_to_the_safe_pose():
    """From the arms held forward (the cut test's pose, 1.37 rad away) in about the
    minimum-jerk time at Pepper's limits, never past it; from an arm raised high the
    velocity limit makes it take longer, still within 1 s."""
    held = safe_move(hold_pose(FORWARD), 3.0)
    assert held["reached_s"] <= 0.5 and held["overshoot_rad"] <= 0.02
    assert safe_move(hold_pose(REST_POSE), 3.0)["reached_s"] <= 0.35
    raised = SAFE.copy()
    raised[INDEX["RShoulderPitch"]] = -1.5
    r = safe_move(hold_pose(raised), 3.0)
    assert 0.5 < r["reached_s"] <= 1.0 and r["overshoot_rad"] <= 0.02
