import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from common.joints import LOWER, REST_POSE, SAFE_POSE, UPPER, VMAX
from services.motion.safety import SafetyConfig, SafetyError, make_safe, violations
from tests.motion.helpers import gesture

CFG = SafetyConfig()


def assert_safe(out, cfg=CFG):
    t, a = out.times, out.angles
    assert np.all(np.isfinite(t)) and np.all(np.isfinite(a))
    assert a.shape == (len(t), 12)
    assert t[0] == 0.0
    assert np.all(np.diff(t) > 0)
    assert np.all(a >= cfg.lower - 1e-12) and np.all(a <= cfg.upper + 1e-12)
    assert np.all(a >= LOWER) and np.all(a <= UPPER)
    if len(t) > 1:
        v = np.abs(np.diff(a, axis=0)) / np.diff(t)[:, None]
        assert np.all(v <= VMAX), float(np.max(v / VMAX))
    v = violations(t, a, amax=cfg.amax * (1 + 1e-4))
    assert v == {"nonfinite": 0, "position": 0, "velocity": 0, "acceleration": 0}


wild = st.floats(allow_nan=True, allow_infinity=True, width=64)
sane = st.floats(-4.0, 4.0)


@st.composite
def trajectories(draw):
    n = draw(st.integers(1, 120))
    elems = draw(st.sampled_from([wild, sane, st.floats(-1e300, 1e300)]))
    angles = draw(hnp.arrays(np.float64, (n, 12), elements=elems))
    times = draw(
        st.one_of(
            hnp.arrays(np.float64, (n,), elements=wild),
            st.just(np.zeros(n)),
            st.just(-np.arange(n, dtype=float)),
            st.floats(1e-6, 1.0).map(lambda dt: np.arange(n) * dt),
        )
    )
    start = draw(st.one_of(st.sampled_from([None, REST_POSE, SAFE_POSE]), hnp.arrays(np.float64, (12,), elements=wild)))
    end = draw(st.sampled_from([None, REST_POSE]))
    return times, angles, start, end


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(trajectories())
def test_output_never_leaves_limits(case):
    times, angles, start, end = case
    out = make_safe(times, angles, CFG, start_pose=start, end_pose=end)
    assert_safe(out)
    assert out.main_start <= out.main_end <= out.duration


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 30).filter(lambda k: k != 12), st.integers(0, 5))
def test_wrong_joint_count_rejected(cols, n):
    with pytest.raises(SafetyError):
        make_safe(np.arange(n, dtype=float), np.zeros((n, cols)))


def test_wrong_shapes_rejected():
    with pytest.raises(SafetyError):
        make_safe(np.zeros(3), np.zeros((4, 12)))
    with pytest.raises(SafetyError):
        make_safe(np.zeros(0), np.zeros((0, 12)))
    with pytest.raises(SafetyError):
        make_safe([0.0], [["a"] * 12])


def test_slow_in_limit_trajectory_passes_unchanged():
    t, a = gesture(4.0, 101, amp=0.4)
    out = make_safe(t, a, CFG)
    np.testing.assert_array_equal(out.angles, a)
    np.testing.assert_allclose(out.times, t, atol=1e-12)
    assert out.report["clamped_values"] == 0 and out.report["uniform_slowdown"] == 1.0


def test_too_fast_trajectory_reaches_every_target_later():
    t, a = gesture(4.0, 101, amp=0.8)
    fast = t / 20.0
    assert violations(fast, a)["velocity"] > 0
    out = make_safe(fast, a, CFG)
    assert_safe(out)
    # every frame kept, in order, and reached later; a sharp corner is only rounded
    j, worst = 0, 0.0
    for i in range(len(a)):
        dist = np.max(np.abs(out.angles[j : j + 20] - a[i]), axis=1)  # the next few frames
        k = int(np.argmin(dist))
        worst = max(worst, float(dist[k]))
        j += k
        assert out.times[j] >= fast[i] - 1e-12
    assert worst < 0.02
    np.testing.assert_array_equal(out.angles[-1], a[-1])
    assert out.report["corners_blended"] < 10
    assert out.duration > fast[-1] * 2
    assert out.report["clamped_values"] == 0


def test_nan_and_inf_repaired_by_holding():
    t, a = gesture(2.0, 51)
    a[10:15, 3] = np.nan
    a[20, 5] = np.inf
    out = make_safe(t, a, CFG)
    assert_safe(out)
    assert out.report["nonfinite_repaired"] == 6
    assert np.all(out.angles[10:15, 3] == out.angles[9, 3])


def test_blend_from_current_pose_and_back_to_rest():
    t, a = gesture(2.0, 51)
    a = a.copy()
    a[:, 2] -= 1.0  # first frame far from the safe pose
    out = make_safe(t, a, CFG, start_pose=SAFE_POSE, end_pose=REST_POSE)
    assert_safe(out)
    np.testing.assert_allclose(out.angles[0], np.clip(SAFE_POSE, CFG.lower, CFG.upper))
    np.testing.assert_allclose(out.angles[-1], REST_POSE)
    assert out.main_start > 0.2 and out.duration - out.main_end > 0.2
    i = int(np.searchsorted(out.times, out.main_start))
    np.testing.assert_allclose(out.angles[i], np.clip(a[0], CFG.lower, CFG.upper))


def test_one_frame():
    out = make_safe([5.0], [REST_POSE + 10.0], CFG, start_pose=REST_POSE)
    assert_safe(out)
    np.testing.assert_allclose(out.angles[-1], CFG.upper)


@pytest.mark.slow
def test_hundred_thousand_noisy_frames():
    rng = np.random.default_rng(1)
    n = 100_000
    out = make_safe(
        np.cumsum(rng.uniform(-0.001, 0.01, n)),
        rng.normal(0, 3, (n, 12)),
        CFG,
        start_pose=REST_POSE,
        end_pose=REST_POSE,
    )
    assert_safe(out)
    assert out.report["input_frames"] == n


def test_violations_counts_input_problems():
    t, a = gesture(1.0, 26)
    a = a.copy()
    a[3, 0] = 5.0
    a[4, 1] = np.nan
    v = violations(t, a)
    assert v["position"] == 1 and v["nonfinite"] == 1 and v["velocity"] >= 1
