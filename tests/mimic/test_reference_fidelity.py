import math

import numpy as np
import pytest

from common.joints import INDEX, REST_POSE, within_limits
from common.pepper import arms_fk
from services.mimic.fidelity import best_reachable, limb_errors, summarize
from services.mimic.landmarks import L_ELBOW, L_WRIST, PoseObs
from services.mimic.mapping import MapOptions, map_pose, person_limbs
from services.mimic.pipeline import Mimic
from services.mimic.reference2d import Reference2D
from tests.mimic.synth import person


def test_reference2d_basic_poses():
    ref = Reference2D(REST_POSE)
    down = ref.map(person())  # first frame: bone lengths and ratios
    assert down[INDEX["LShoulderPitch"]] == pytest.approx(math.pi / 2, abs=0.05)
    assert abs(down[INDEX["HeadYaw"]]) < 1e-6 and abs(down[INDEX["HipPitch"]]) < 1e-6
    t = ref.map(person(("out_L", "out_L"), ("out_R", "out_R")))
    assert t[INDEX["LShoulderRoll"]] > 1.4 and t[INDEX["RShoulderRoll"]] < -1.4
    fwd = ref.map(person(("forward", "forward"), ("forward", "forward")))
    assert abs(fwd[INDEX["LShoulderPitch"]]) < 0.1  # all length is depth: towards the camera
    assert within_limits(np.stack([down, t, fwd]))
    assert np.allclose(ref.map(None), fwd)  # no person: repeats the last output


def test_reference2d_confuses_backwards_with_forwards_world3d_does_not():
    back = person(([-1, 0, -0.2], [-1, 0, -0.2]), ("down", "down"))
    ref = Reference2D(REST_POSE)
    ref.map(person())
    r = ref.map(back)
    w = map_pose(back, MapOptions(), REST_POSE).angles
    limbs = person_limbs(back, MapOptions())
    assert limb_errors(r, limbs)["L_upper"] > 90  # mirrored through the image plane
    assert limb_errors(w, limbs)["L_upper"] < limb_errors(r, limbs)["L_upper"] - 30


def test_limb_errors_zero_for_the_robots_own_pose():
    q = REST_POSE.copy()
    fk = arms_fk(q)
    limbs = {s: (fk[s].upper_dir, fk[s].fore_dir) for s in "LR"}
    err = limb_errors(q, limbs)
    assert set(err) == {"L_upper", "L_fore", "R_upper", "R_fore"} and max(err.values()) < 1e-6
    bu, bf = best_reachable("L", *limbs["L"])
    assert bu < 0.5 and bf < 0.5


def test_best_reachable_reports_what_limits_forbid():
    # forearm folded back onto the upper arm: elbow roll stops at 89.5 deg
    bu, bf = best_reachable("L", np.array([0.0, 0, -1]), np.array([0.0, 0, 1]))
    assert bu + bf > 30


def test_summarize():
    s = summarize([{"L_upper": 1.0, "L_fore": 3.0}, {"L_upper": 5.0}])
    assert s["mean"] == 3.0 and s["samples"] == 3 and s["per_limb"]["L_upper"]["n"] == 2
    assert summarize([])["mean"] is None


def test_mimic_step_without_person_and_reference_method():
    m = Mimic("world-3d", REST_POSE)
    st = m.step(0.0, None)
    assert not st.person and np.allclose(st.angles, REST_POSE)
    st = m.step(0.04, person(left=("up", "up")))
    assert st.person and st.seen == 12 and set(st.limbs) == {"L", "R"}
    r = Mimic("reference-2d", REST_POSE).step(0.0, person())
    assert r.person and within_limits(r.angles)
    with pytest.raises(ValueError):
        Mimic("nope", REST_POSE)


def test_hidden_wrist_unseen_even_if_visibility_is_high():
    obs = person(left=("up", "up"))
    img = obs.image.copy()
    img[L_WRIST, 1] = 1.6  # far below the picture
    img[L_ELBOW, 1] = 1.4
    o2 = PoseObs(obs.world, img, obs.visibility, 1000, 1000)
    m = map_pose(o2, MapOptions(), REST_POSE)
    assert not m.seen[INDEX["LShoulderPitch"]] and m.seen[INDEX["RShoulderPitch"]]
