"""The camera bridge (`medgest bridge camera FILE|DEVICE`) and the bridge command group."""

import argparse
import threading
import time

import numpy as np
import pytest

from apps.bridges import cli
from common import keys
from common.messages import CameraFrame
from tests.bridges.helpers import medgest
from tests.conftest import wait_matched
from tests.mimic.conftest import DANCE, need


def test_register_adds_bridge_with_audio_camera_and_naoqi():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="command")
    cli.register(sub)
    assert set(sub.choices) == {"bridge"}
    acts = next(a for a in sub.choices["bridge"]._actions if a.dest == "action").choices
    assert {"audio", "camera", "naoqi"} <= set(acts)
    a = p.parse_args(
        ["bridge", "camera", "x.mp4", "--fps", "10", "--loop", "--start-at", "5", "--connect", "tcp/1.2.3.4:7447"]
    )
    assert a.loop and a.start_at == 5.0 and a.connect == ["tcp/1.2.3.4:7447"]


def test_bad_inputs_exit_2(tmp_path, capsys):
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(b"not a video at all")
    assert medgest("camera", str(tmp_path / "missing.mp4")) == 2
    assert medgest("camera", str(junk)) == 2
    assert medgest("camera", str(junk), "--fps", "0") == 2
    capsys.readouterr()
    for kind, source in (("camera", str(junk)), ("audio", str(junk))):  # both publishers, checked alike
        assert medgest(kind, source, "--robot", "*") == 2
        assert "must name one robot" in capsys.readouterr().out
        assert medgest(kind, source, "--start-at", "nan") == 2
        assert "--start-at must be a Unix time" in capsys.readouterr().out


@pytest.mark.slow
def test_camera_publishes_paced_frames_on_the_bus(bus_pair, collector):
    from apps.bridges.camera import publish
    from services.mimic.frames import open_source

    listener, cam = bus_pair
    listener.subscribe(keys.CAMERA, CameraFrame, collector)
    wait_matched(cam, keys.key("pepper1", keys.CAMERA))
    start = time.time() + 0.2
    with open_source(str(need(DANCE))) as src:
        n = publish(src, cam, threading.Event(), fps=20.0, start_at=start, width=160, duration=0.5)
    assert n == 10
    got = collector.wait_for(10, timeout=10)
    assert len(got) >= 8  # latest-only QoS may drop under load, but not on an idle loopback
    for f in got:
        assert f.image.dtype == np.uint8 and f.image.shape == (160, 160, 3)
        assert f.t == pytest.approx(start + f.seq / 20.0)
    assert time.time() >= start + 0.45  # paced in real time, not dumped at once


def _tiny_clip(path, n=5, fps=50.0, size=(1280, 720)):
    import cv2

    w = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, size)
    for i in range(n):
        w.write(np.full((size[1], size[0], 3), 40 * i, np.uint8))
    w.release()
    return path


def test_camera_loops_with_increasing_times_at_full_size(tmp_path, bus_pair, collector):
    """--loop keeps counting frames (t keeps increasing) until --duration; full-size
    1280x720 frames (2.7 MB each) cross the loopback bus."""
    from apps.bridges.camera import publish
    from services.mimic.frames import open_source

    clip = _tiny_clip(tmp_path / "tiny.mp4")
    listener, cam = bus_pair
    listener.subscribe(keys.CAMERA, CameraFrame, collector)
    wait_matched(cam, keys.key("pepper1", keys.CAMERA))
    start = time.time()
    with open_source(str(clip)) as src:
        assert src.fps == pytest.approx(50.0)
        n = publish(src, cam, threading.Event(), loop=True, start_at=start, duration=0.29)
    assert n == 15  # three passes over the 5-frame clip
    got = collector.wait_for(1, timeout=10)
    assert got and got[0].image.shape == (720, 1280, 3)
    ts = [f.t for f in collector.wait_for(n, timeout=5)]
    assert all(b > a for a, b in zip(ts, ts[1:]))
    assert max(f.seq for f in collector.items) <= 14
