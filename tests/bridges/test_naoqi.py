"""The NAOqi bridge (`medgest bridge naoqi`) against fake ALAudioDevice and ALVideoDevice."""

import threading

import numpy as np

from apps.bridges.naoqi import (
    RGB,
    ALAudioDeviceLike,
    ALVideoDeviceLike,
    AudioBridge,
    Bridge,
    BridgeSettings,
    image_to_frame,
)
from common import keys
from common.messages import AudioChunk, CameraFrame
from tests.conftest import Collector, wait_matched


class FakeSession:
    def __init__(self):
        self.services = {}

    def registerService(self, name, obj):
        self.services[name] = obj
        return 1


class FakeAudioDevice:
    """Calls the registered module back like ALAudioDevice does once subscribed."""

    def __init__(self, session):
        self.session, self.prefs, self.subscribed = session, None, threading.Event()

    def setClientPreferences(self, name, sampleRate, channels, deinterleaved):
        self.prefs = (name, sampleRate, channels, deinterleaved)

    def subscribe(self, name):
        module = self.session.services[name]
        for k in range(3):
            block = (np.arange(1600, dtype="<i2") + k).tobytes()
            module.processRemote(1, 1600, [1000 + k, 100_000 * k], block)
        module.processRemote(1, 1600, [0, 0], b"\x01")  # a torn block
        self.subscribed.set()

    def unsubscribe(self, name):
        pass


class FakeVideoDevice:
    def __init__(self, hang_after=None):
        self.n, self.hang_after, self.free = 0, hang_after, threading.Event()
        self.unsubscribed = []

    def subscribeCamera(self, name, cameraIndex, resolution, colorSpace, fps):
        assert (cameraIndex, colorSpace) == (0, RGB)
        return "h1"

    def getImageRemote(self, handle):
        self.n += 1
        if self.hang_after is not None and self.n > self.hang_after:
            self.free.wait(30)
        if self.n == 2:
            return [4, 4, 3, RGB, 0, 0, b"short"]  # malformed
        img = np.full((16, 20, 3), self.n, np.uint8)
        return [20, 16, 3, RGB, 2000 + self.n, 0, img.tobytes()]

    def releaseImage(self, handle):
        pass

    def unsubscribe(self, handle):
        self.unsubscribed.append(handle)


def test_fakes_satisfy_the_protocols():
    s = FakeSession()
    a: ALAudioDeviceLike = FakeAudioDevice(s)
    v: ALVideoDeviceLike = FakeVideoDevice()
    assert callable(a.setClientPreferences) and callable(v.getImageRemote)


def test_audio_blocks_become_chunks_and_torn_ones_are_counted():
    got = []
    ab = AudioBridge("pepper1", got.append)
    ab.processRemote(4, 2, [10, 500_000], np.array([1, 2, 3, 4, 5, 6, 7, 8], "<i2").tobytes())
    ab.processRemote(1, 10, [10, 0], b"\x00\x00")
    assert len(got) == 1 and ab.rejected == 1
    assert got[0].samples.tolist() == [1, 5] and got[0].t0 == 10.5 and got[0].sample_rate == 16000


def test_image_parsing():
    img = np.arange(8 * 10 * 3, dtype=np.uint8).reshape(8, 10, 3)
    f = image_to_frame("pepper1", 0, [10, 8, 3, RGB, 5, 250_000, img.tobytes()])
    assert f.image.shape == (8, 10, 3) and f.t == 5.25 and np.array_equal(f.image, img)
    for bad in (None, [], [10, 8, 1, 0, 0, 0, b""], [10, 8, 3, RGB, 0, 0, b"x"]):
        try:
            image_to_frame("pepper1", 0, bad)
        except ValueError:
            continue
        raise AssertionError(f"accepted {bad!r}")


def test_bridge_publishes_on_the_bus_and_survives_a_silent_camera(bus_pair):
    a, b = bus_pair
    audio, frames = Collector(), Collector()
    b.subscribe(keys.AUDIO, AudioChunk, audio)
    b.subscribe(keys.CAMERA, CameraFrame, frames)
    wait_matched(a, keys.key("pepper1", keys.AUDIO))
    wait_matched(a, keys.key("pepper1", keys.CAMERA))
    session = FakeSession()
    video = FakeVideoDevice(hang_after=4)
    opened = []

    def factory(url):
        opened.append(url)
        return {"session": session, "audio": FakeAudioDevice(session), "video": video}

    s = BridgeSettings(fps=30, call_timeout_s=0.2, reconnect_s=0.1)
    bridge = Bridge(
        s, "pepper1", lambda m: a.publish(keys.AUDIO, m), lambda m: a.publish(keys.CAMERA, m), factory=factory
    )
    stop = threading.Event()
    th = threading.Thread(target=bridge.run, args=(stop,), daemon=True)
    th.start()
    try:
        assert len(audio.wait_for(3, 10)) == 3
        assert len(frames.wait_for(3, 10)) >= 3
        end = threading.Event()
        for _ in range(200):  # the hung getImageRemote times out and the bridge reconnects
            if len(opened) >= 2:
                break
            end.wait(0.02)
        assert len(opened) >= 2 and bridge.faults >= 1
        assert bridge.rejected_frames == 1 and bridge.audio.rejected >= 1
        assert [c.seq for c in audio.items[:3]] == [0, 1, 2] and frames.items[0].image.shape == (16, 20, 3)
    finally:
        stop.set()
        video.free.set()
        th.join(5)
    assert not th.is_alive()
