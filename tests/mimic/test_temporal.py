import math
import threading

import numpy as np
import pytest

from common.joints import REST_POSE, VMAX, within_limits
from services.mimic.buffer import Entry, PoseBuffer
from services.mimic.filters import OneEuro, PoseTracker, TrackOptions
from services.mimic.keyframes import clip_keyframes, keyframe_indices, window_trajectory

N = 12


def test_one_euro_smooths_noise_and_follows_a_step():
    rng = np.random.default_rng(0)
    f = OneEuro(1, min_cutoff=1.0, beta=0.0)
    mask = np.ones(1, dtype=bool)
    noisy = 0.5 + 0.05 * rng.standard_normal(200)
    out = np.array([f(np.array([x]), 1 / 30, mask)[0] for x in noisy])
    assert np.std(out[50:]) < 0.4 * np.std(noisy[50:])
    assert abs(np.mean(out[50:]) - 0.5) < 0.02
    g = OneEuro(1, min_cutoff=1.0, beta=1.0)
    for _ in range(60):
        y = g(np.array([1.0]), 1 / 30, mask)[0]
    assert y == pytest.approx(1.0, abs=1e-6)


def test_unseen_joint_holds_then_relaxes_without_jumps():
    opts = TrackOptions(hold_s=0.5, relax_tau_s=0.3, smooth=False)
    tr = PoseTracker(REST_POSE, opts)
    pose = REST_POSE.copy()
    pose[2] = -1.0  # LShoulderPitch raised
    seen = np.ones(N, dtype=bool)
    dt = 1 / 25
    t = 0.0
    for _ in range(50):
        out = tr.update(t, pose, seen)
        t += dt
    assert out[2] == pytest.approx(-1.0, abs=1e-6)
    hidden = np.zeros(N, dtype=bool)
    trace = []
    for _ in range(100):  # 4 s without anyone
        prev = tr.out.copy()
        out = tr.update(t, pose * 0 + 3.0, hidden)  # what a bad mapping would say is ignored
        trace.append(out[2])
        assert np.all(np.abs(out - prev) <= opts.speed_fraction * VMAX * dt + 1e-9)
        assert within_limits(out)
        t += dt
    hold = int(0.5 / dt)
    assert trace[hold - 2] == pytest.approx(-1.0)  # held
    assert trace[-1] == pytest.approx(REST_POSE[2], abs=0.02)  # relaxed to neutral
    # back in view far away: it moves there at the speed limit, never at once
    pose2 = REST_POSE.copy()
    pose2[2] = -2.0
    prev = tr.out.copy()
    out = tr.update(t, pose2, seen)
    assert abs(out[2] - prev[2]) <= opts.speed_fraction * VMAX[2] * dt + 1e-9
    assert abs(out[2] - prev[2]) > 0.05


def test_first_frame_starts_where_the_person_is():
    tr = PoseTracker(REST_POSE, TrackOptions())
    pose = REST_POSE.copy()
    pose[6] = 0.0
    out = tr.update(10.0, pose, np.ones(N, dtype=bool))
    assert out[6] == pytest.approx(0.0)


def test_buffer_window_order_and_span():
    b = PoseBuffer(span_s=1.0)
    for i in range(50):
        assert b.append(Entry(100 + i * 0.04, np.full(N, i, float), i % 2 == 0))
    assert not b.append(Entry(100.0, np.zeros(N), True))  # older than latest: refused
    assert b.latest_t == pytest.approx(100 + 49 * 0.04)
    assert b.earliest_t >= b.latest_t - 1.0
    w = b.window(101.0, 101.5)
    assert len(w) > 0 and w.times[0] >= 101.0 and w.times[-1] <= 101.5
    assert np.all(np.diff(w.times) > 0) and w.angles.shape == (len(w), N)
    assert len(b.window(200.0, 201.0)) == 0


def test_buffer_stalled():
    b = PoseBuffer()
    assert not b.stalled(0.0)  # nothing yet: the camera may still be starting
    b.append(Entry(1.0, np.zeros(N), True))
    assert not b.stalled(60.0)
    assert b.stalled(-1.0)


def test_buffer_wait_until_is_woken_by_append():
    b = PoseBuffer()
    b.append(Entry(1.0, np.zeros(N), True))
    assert not b.wait_until(2.0, timeout=0.01)
    got = []
    th = threading.Thread(target=lambda: got.append(b.wait_until(2.0, timeout=10)))
    th.start()
    b.append(Entry(2.5, np.zeros(N), True))
    th.join(5)
    assert got == [True]


def test_keyframe_indices():
    assert keyframe_indices(1, 12).tolist() == [0]
    assert keyframe_indices(25, 12).tolist() == [0, 12, 24]
    assert keyframe_indices(26, 12).tolist() == [0, 12, 24, 25]
    assert keyframe_indices(5, 1).tolist() == [0, 1, 2, 3, 4]
    with pytest.raises(ValueError):
        keyframe_indices(5, 0)


def test_clip_keyframes_keep_the_clip_duration():
    angles = np.tile(REST_POSE, (195, 1))
    t, a = clip_keyframes(angles, 25.0, 12)
    assert t[0] == 0 and t[-1] == pytest.approx(194 / 25)
    assert len(t) == len(keyframe_indices(195, 12)) and a.shape == (len(t), N)


def test_window_trajectory_duration_and_person():
    ts = 50.0 + np.arange(0.02, 2.0, 0.04)
    angles = np.tile(REST_POSE, (len(ts), 1)) + np.arange(len(ts))[:, None] * 0.001
    kt, ka, info = window_trajectory(ts, angles, np.ones(len(ts), bool), 50.0, 52.0, 12, REST_POSE)
    assert kt[0] == 0 and kt[-1] == pytest.approx(2.0) and np.all(np.diff(kt) > 0)
    assert info["frames"] == len(ts) and info["frames_with_person"] == len(ts)
    assert np.allclose(ka[1], angles[12])
    kt, ka, info = window_trajectory(ts, angles, np.zeros(len(ts), bool), 50.0, 52.0, 12, REST_POSE)
    assert info["frames_with_person"] == 0 and kt.tolist() == [0.0, 2.0]
    assert np.allclose(ka, REST_POSE)
    kt, ka, info = window_trajectory(np.zeros(0), np.zeros((0, N)), np.zeros(0, bool), 5.0, 5.0, 12, REST_POSE)
    assert kt.tolist() == [0.0] and info["frames"] == 0
    one = window_trajectory(np.array([50.5]), angles[:1], np.ones(1, bool), 50.0, 51.0, 12, REST_POSE)
    assert one[0].tolist() == [0.0, 1.0] and math.isclose(one[1][0, 0], angles[0, 0])
