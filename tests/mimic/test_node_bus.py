"""The service on a real bus: camera frames and labels in, trajectories out."""

import threading

import msgpack
import numpy as np
import pytest

from common import keys
from common.codec import _pack_default
from common.joints import N_JOINTS, REST_POSE, within_limits
from common.messages import CameraFrame, Label, SpeechAct, Trajectory
from services.mimic.config import Settings
from services.mimic.core import MimicCore
from services.mimic.node import serve
from tests.conftest import wait_matched

pytestmark = pytest.mark.slow
T0 = 1_000_000.0


def label(kind, uid, t0, t1):
    return Label(
        robot="pepper1", utterance_id=uid, label=kind, confidence=0.9, backend="test", latency_ms=1.0, t0=t0, t1=t1
    )


def test_frames_and_labels_in_trajectories_out(bus_pair, collector, raise_frames, estimator_factory):
    svc, test = bus_pair
    settings = Settings(wait_for_frames_s=0.3, state_period_s=0.2)
    core = MimicCore(settings, estimator_factory())
    stop = threading.Event()
    th = threading.Thread(target=serve, args=(settings, svc, stop), kwargs={"core": core}, daemon=True)
    th.start()
    try:
        test.subscribe(keys.MIMIC_TRAJECTORY, Trajectory, collector)
        wait_matched(svc, keys.key("pepper1", keys.MIMIC_TRAJECTORY))
        wait_matched(test, keys.key("pepper1", keys.CAMERA))
        wait_matched(test, keys.key("pepper1", keys.LABEL))
        cam_key = keys.key("pepper1", keys.CAMERA)
        # 0.8 s of an empty (black) room, then the clip: one frame at a time, each
        # published once the previous one is in the buffer (no skipping in the test)
        blank = np.zeros((360, 640, 3), np.uint8)
        frames = [blank] * 20 + raise_frames[:80]
        for i, img in enumerate(frames):
            t = T0 + i / 25.0
            test.publish(keys.CAMERA, CameraFrame(robot="pepper1", seq=i, t=t, image=img))
            assert core.buffer.wait_until(t, timeout=10), f"frame {i} never processed"
        # malformed input: garbage bytes, a wrong-shaped image, a frame from the past
        test.publish_raw(cam_key, b"\x00not msgpack")
        good = CameraFrame(robot="pepper1", seq=999, t=T0 + 99, image=blank)
        body = {"_type": "CameraFrame", **{k: getattr(good, k) for k in CameraFrame.model_fields}}
        body["image"] = np.zeros((360, 640), np.uint8)  # grey, not RGB: wrong shape
        test.publish_raw(cam_key, msgpack.packb(body, default=_pack_default, use_bin_type=True))
        test.publish(keys.CAMERA, CameraFrame(robot="pepper1", seq=1000, t=T0, image=blank))
        test.publish(keys.LABEL, label(SpeechAct.NEITHER, "u-neither", T0, T0 + 1))
        test.publish(keys.LABEL, label(SpeechAct.INSTRUCTION, "u-empty-room", T0, T0 + 0.7))
        test.publish(keys.LABEL, label(SpeechAct.CONSENT, "u-gesture", T0 + 0.8, T0 + 3.96))
        test.publish(keys.LABEL, label(SpeechAct.INSTRUCTION, "u-no-frames", T0 + 50, T0 + 52))
        got = collector.wait_for(3, timeout=15)
        by_id = {t.utterance_id: t for t in got}
        assert set(by_id) == {"u-empty-room", "u-gesture", "u-no-frames"}  # NEITHER ignored
        g = by_id["u-gesture"]
        assert g.source == "mimic" and g.angles.shape[1] == N_JOINTS and within_limits(g.angles)
        assert g.times[0] == 0 and g.times[-1] == pytest.approx(3.16)
        assert g.info["frames"] == 80 and g.info["frames_with_person"] == 80
        assert g.info["method"] == "world-3d" and g.info["complete"]
        assert len(g.times) == len(range(0, 80, 12)) + 1
        assert g.info["wait_ms"] < 50
        empty = by_id["u-empty-room"]
        assert empty.info["frames"] > 0 and empty.info["frames_with_person"] == 0
        assert np.allclose(empty.angles, REST_POSE) and empty.times[-1] == pytest.approx(0.7)
        none = by_id["u-no-frames"]
        assert none.info["frames"] == 0 and not none.info["complete"] and none.times[-1] == pytest.approx(2.0)
        # rejections were counted (bus: undecodable + robot mismatch; core: the past frame)
        deadline = threading.Event()
        for _ in range(100):
            if svc.snapshot().get("rejected.camera/frame", 0) >= 3:
                break
            deadline.wait(0.05)
        snap = svc.snapshot()
        assert snap.get("rejected.camera/frame", 0) >= 3, snap
        assert snap.get("labels_ignored", 0) == 1
        assert core.frames == 100
    finally:
        stop.set()
        th.join(5)
