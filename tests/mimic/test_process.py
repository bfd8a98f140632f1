"""`python -m services.mimic` as its own process on a real bus."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from common import keys
from common.messages import CameraFrame, Label, SpeechAct, Trajectory
from tests.conftest import wait_matched

pytestmark = pytest.mark.slow


def test_service_process_answers_a_label(bus_pair, collector, endpoint, raise_frames):
    listener, _ = bus_pair
    env = {**os.environ, "MEDGEST_MIMIC__WAIT_FOR_FRAMES_S": "5"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "services.mimic", "--connect", endpoint, "--set", "keyframe_every=5"],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
    )
    try:
        listener.subscribe(keys.MIMIC_TRAJECTORY, Trajectory, collector)
        wait_matched(listener, keys.key("pepper1", keys.LABEL), timeout=60)
        wait_matched(listener, keys.key("pepper1", keys.CAMERA), timeout=60)
        t0 = time.time()
        frames = raise_frames[40:90]
        # the label comes first: the service waits for the frames up to t1
        listener.publish(
            keys.LABEL,
            Label(
                robot="pepper1",
                utterance_id="u1",
                label=SpeechAct.CONSENT,
                confidence=1.0,
                backend="test",
                latency_ms=0.0,
                t0=t0,
                t1=t0 + (len(frames) - 1) / 25,
            ),
        )
        for i, img in enumerate(frames):
            listener.publish(keys.CAMERA, CameraFrame(robot="pepper1", seq=i, t=t0 + i / 25, image=img))
        got = collector.wait_for(1, timeout=30)
        assert got, "no trajectory from the service process"
        tr = got[0]
        assert tr.utterance_id == "u1" and tr.source == "mimic"
        assert tr.times[-1] == pytest.approx(49 / 25) and tr.info["frames_with_person"] > 0
        assert tr.info["keyframe_every"] == 5 and np.all(np.diff(tr.times) > 0)
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            out, _ = proc.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
    assert proc.returncode == 0, out.decode(errors="replace")[-2000:]
