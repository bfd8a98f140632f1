import threading
import time

import numpy as np
import pytest

from common.joints import JOINT_NAMES, REST_POSE, SAFE_POSE
from services.motion import backends
from services.motion.backends.base import (
    Backend,
    BackendError,
    BackendTimeout,
    call_with_deadline,
)
from services.motion.backends.record import read_record
from services.motion.config import Settings
from services.motion.model import URDF_PATH, urdf_text
from tests.motion.helpers import label, playing, traj


def test_committed_urdf_is_the_generated_one():
    assert URDF_PATH.read_text() == urdf_text()


def test_urdf_kinematics_match_common_pepper():
    import pybullet as p

    from common.pepper import arms_fk
    from services.motion.backends.sim import load_robot

    c = p.connect(p.DIRECT)
    try:
        body, joints = load_robot(c)
        q = np.array([0.3, -0.2, 0.2, 0.5, -1.0, -0.8, -0.5, -0.3, 1.2, 0.6, 0.2, -0.3])
        for j, v in zip(joints, q):
            p.resetJointState(body, j, v, physicsClientId=c)
        names = {
            p.getJointInfo(body, i, physicsClientId=c)[1].decode(): i
            for i in range(p.getNumJoints(body, physicsClientId=c))
        }
        ts = p.getLinkState(body, names["TorsoFixed"], computeForwardKinematics=True, physicsClientId=c)
        rot = np.array(p.getMatrixFromQuaternion(ts[5])).reshape(3, 3)
        fk = arms_fk(q)
        for side in "LR":
            el = p.getLinkState(body, names[f"{side}ElbowYaw"], computeForwardKinematics=True, physicsClientId=c)[4]
            np.testing.assert_allclose(rot.T @ (np.array(el) - ts[4]), fk[side].elbow, atol=1e-6)
        info = {
            p.getJointInfo(body, j, physicsClientId=c)[1].decode(): p.getJointInfo(body, j, physicsClientId=c)[8:10]
            for j in joints
        }
        assert list(info) == list(JOINT_NAMES)
    finally:
        p.disconnect(physicsClientId=c)


def test_factory_by_name_and_unknown_name():
    b = backends.create("pybullet", Settings())
    assert b.name == "pybullet"
    with pytest.raises(ValueError, match="accepted: pybullet, naoqi, record"):
        backends.create("ros", Settings())


def test_pybullet_follows_position_commands():
    with backends.create("pybullet", Settings()) as b:
        np.testing.assert_allclose(b.read(), REST_POSE, atol=1e-9)
        target = REST_POSE.copy()
        target[2] = 0.5
        for s in np.linspace(0, 1, 50):
            b.send(REST_POSE + s * (target - REST_POSE))
        for _ in range(50):
            b.send(target)
        assert abs(b.read()[2] - 0.5) < 0.02
        b.set_stiffness(False)
    assert not b.is_connected


def test_record_backend_writes_what_it_sends(tmp_path):
    path = tmp_path / "rec.jsonl"
    with backends.create("record", Settings(record_path=str(path))) as b:
        b.send(REST_POSE)
        b.send(SAFE_POSE)
    t, a = read_record(path)
    assert len(t) == 2
    np.testing.assert_allclose(a[1], SAFE_POSE, atol=1e-6)


def test_deadline_leaves_a_hanging_call_behind():
    release = threading.Event()
    t0 = time.monotonic()
    with pytest.raises(BackendTimeout):
        call_with_deadline(release.wait, 30, timeout=0.1, what="hang")
    assert time.monotonic() - t0 < 1.0
    release.set()

    def boom():
        raise RuntimeError("boom")

    with pytest.raises(BackendError, match="boom"):
        call_with_deadline(boom, timeout=1)


class FlakyBackend(Backend):
    """Answers until ``hang`` is set, then blocks every send (a robot that stopped answering)."""

    name = "flaky"

    def __init__(self, hang_connect: bool = False):
        self.hang = threading.Event()
        self.hang_connect = hang_connect
        self.connected = False
        self.sent: list[tuple[float, np.ndarray]] = []
        self.unblock = threading.Event()

    def connect(self):
        if self.hang_connect:
            self.unblock.wait(60)
        self.connected = True

    @property
    def is_connected(self):
        return self.connected

    def send(self, positions):
        if self.hang.is_set():
            raise BackendTimeout("send did not answer")
        self.sent.append((time.monotonic(), positions.copy()))
        return positions

    def disconnect(self):
        self.connected = False

    def read(self):
        return REST_POSE.copy()


def _wait(cond, timeout=5.0):
    end = time.monotonic() + timeout
    ev = threading.Event()
    while time.monotonic() < end and not cond():
        ev.wait(0.005)
    return cond()


def _sole_outcome(outs):
    """The one outcome published so far (a test that expects exactly one)."""
    (o,) = [o for out in outs for o in out.outcomes]
    return o


def _at_safe_pose(b, e):
    """The last command sent is the safe pose, clamped to the arbiter's limits."""
    safe = np.clip(SAFE_POSE, e.cfg.safety.lower, e.cfg.safety.upper)
    return bool(b.sent) and np.allclose(b.sent[-1][1], safe, atol=1e-6)


def test_hanging_connect_never_hangs_the_arbiter():
    b = FlakyBackend(hang_connect=True)
    with playing(b, None, connect_timeout_s=0.2, reconnect_s=0.2) as (e, ctl, outs, stop):
        try:
            ctl.on_label(label("c1"))
            ctl.on_trajectory(traj("c1"))
            assert _wait(lambda: any(o.outcomes for o in outs), 3.0)
            o = _sole_outcome(outs)
            assert o.status == "dropped" and "backend fault" in o.reason and "connect" in o.reason
            assert _wait(lambda: len(ctl.tick_starts) > 20)  # the loop keeps ticking
        finally:
            stop.set()
            b.unblock.set()


def test_backend_that_stops_answering_faults_then_recovers_to_safe_pose():
    b = FlakyBackend()
    with playing(b, "b1") as (e, ctl, outs, stop):
        assert _wait(lambda: len(b.sent) > 10)
        b.hang.set()
        t_fail = time.monotonic()
        assert _wait(lambda: any(o.outcomes for o in outs), 1.0)
        assert time.monotonic() - t_fail < 0.5
        o = _sole_outcome(outs)
        assert "backend fault" in o.reason
        b.hang.clear()
        assert _wait(lambda: _at_safe_pose(b, e), 5.0)


class StallingBackend(FlakyBackend):
    """Answers, but once ``stall`` is set its next send takes 0.5 s: the machine, not the
    robot, stalled (a loaded 2-core host), so the loop misses its watchdog."""

    name = "stalling"

    def __init__(self):
        super().__init__()
        self.stall = threading.Event()

    def send(self, positions):
        if self.stall.is_set():
            self.stall.clear()
            time.sleep(0.5)
        return super().send(positions)


def test_a_stalled_control_loop_faults_then_takes_gestures_again():
    b = StallingBackend()
    with playing(b, "s1") as (e, ctl, outs, stop):
        assert _wait(lambda: len(b.sent) > 10)
        b.stall.set()
        assert _wait(lambda: any(o.outcomes for o in outs), 2.0)
        o = _sole_outcome(outs)
        assert o.status == "dropped" and "control loop silent" in o.reason
        # back on time: the safe pose from where the robot is, and the fault cleared
        assert _wait(lambda: e.fault is None and _at_safe_pose(b, e), 5.0)
        ctl.on_label(label("s2"))
        ctl.on_trajectory(traj("s2"))
        assert _wait(lambda: any(o.utterance_id == "s2" for out in outs for o in out.outcomes), 5.0)
        (o2,) = [o for out in outs for o in out.outcomes if o.utterance_id == "s2"]
        assert o2.status == "executed", o2.reason
