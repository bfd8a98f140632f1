import threading
import time

import numpy as np
import pytest

from common.joints import JOINT_NAMES, REST_POSE
from services.motion.backends.base import BackendError, BackendTimeout
from services.motion.backends.naoqi import ALMotionLike, NaoqiBackend
from tests.motion.helpers import playing


class FakeALMotion:
    """Stands in for the robot's ALMotion proxy: same methods, records the calls."""

    def __init__(self):
        self.angles = REST_POSE.copy()
        self.calls: list[tuple] = []
        self.stiff = np.zeros(12)
        self.hang = threading.Event()
        self.unhang = threading.Event()

    def _maybe_hang(self):
        if self.hang.is_set():
            self.unhang.wait(30)

    def angleInterpolation(self, names, angleLists, timeLists, isAbsolute):
        self.calls.append(("angleInterpolation", list(names), angleLists, timeLists, isAbsolute))
        self.angles = np.array([lst[-1] for lst in angleLists])

    def setAngles(self, names, angles, fractionMaxSpeed):
        self._maybe_hang()
        assert list(names) == list(JOINT_NAMES)
        self.calls.append(("setAngles", list(angles), fractionMaxSpeed))
        self.angles = np.array(angles)

    def setStiffnesses(self, names, stiffnesses):
        self.calls.append(("setStiffnesses", list(stiffnesses)))
        self.stiff = np.array(stiffnesses)

    def getAngles(self, names, useSensors):
        self._maybe_hang()
        return list(self.angles)


def test_fake_satisfies_the_protocol_used_by_the_backend():
    fake: ALMotionLike = FakeALMotion()  # type-checks structurally
    for name in ("angleInterpolation", "setAngles", "setStiffnesses", "getAngles"):
        assert callable(getattr(fake, name))


def test_send_stiffness_read_play():
    fake = FakeALMotion()
    with NaoqiBackend("tcp://robot:9559", factory=lambda url: (fake, None)) as b:
        assert b.is_connected
        q = REST_POSE.copy()
        q[2] = 9.0  # out of range: the backend clips as a last guard
        sent = b.send(q)
        assert sent[2] <= 2.08567 and fake.calls[-1][0] == "setAngles"
        b.set_stiffness(True)
        assert np.all(fake.stiff == 1.0)
        np.testing.assert_allclose(b.read(), sent)
        b.play(np.array([0.0, 0.5, 1.0]), np.stack([REST_POSE] * 3))
        name, names, angle_lists, time_lists, absolute = fake.calls[-1]
        assert name == "angleInterpolation" and absolute and len(angle_lists) == 12 and time_lists[0][0] > 0
    assert not b.is_connected


def test_connect_that_hangs_times_out():
    release = threading.Event()

    def hanging(url):
        release.wait(30)
        return FakeALMotion(), None

    b = NaoqiBackend("tcp://10.255.255.1:9559", connect_timeout_s=0.2, factory=hanging)
    t0 = time.monotonic()
    with pytest.raises(BackendTimeout):
        b.connect()
    assert time.monotonic() - t0 < 1.0 and not b.is_connected
    release.set()


def test_real_qi_connection_refused_is_a_backend_error():
    b = NaoqiBackend("tcp://127.0.0.1:1", connect_timeout_s=5.0)
    with pytest.raises(BackendError):
        b.connect()


def test_robot_that_stops_answering_faults_the_arbiter():
    fake = FakeALMotion()
    b = NaoqiBackend("tcp://robot:9559", call_timeout_s=0.1, factory=lambda url: (fake, None))
    with playing(b, "r1") as (e, ctl, outs, stop):
        try:
            end = time.monotonic() + 5
            while time.monotonic() < end and sum(c[0] == "setAngles" for c in fake.calls) < 10:
                stop.wait(0.01)
            fake.hang.set()
            t_hang = time.monotonic()
            while time.monotonic() < end and not any(o.outcomes for o in outs):
                stop.wait(0.01)
            (o,) = [o for out in outs for o in out.outcomes]
            assert "backend fault" in o.reason and time.monotonic() - t_hang < 0.5
            ticks = len(ctl.tick_starts)
            stop.wait(0.3)
            assert len(ctl.tick_starts) > ticks + 5  # the loop goes on while the robot is silent
        finally:
            stop.set()
            fake.unhang.set()
