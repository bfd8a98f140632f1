"""The NAOqi bridge: Pepper's front microphone (ALAudioDevice) and top camera
(ALVideoDevice) onto the bus as AudioChunk / CameraFrame. CONTRACT:

Writes ``keys.AUDIO`` (medgest/<robot>/audio/chunk): AudioChunk, int16 mono 16 kHz
from the front microphone, t0 = the robot's timestamp of the block; ``keys.CAMERA``
(camera/frame): CameraFrame, RGB from the top camera, t = the image timestamp.
Both use the robot's clock, so audio and video times agree. Settings: BridgeSettings
(``[bridge]`` table). Run: ``medgest bridge naoqi --set naoqi_url=tcp://pepper:9559``.

As for ALMotion, the SDK is described by the methods called (``ALAudioDeviceLike``,
``ALVideoDeviceLike``); every call runs under a deadline, a silent robot is
reconnected, and a malformed image or buffer is counted and skipped.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from typing import Any, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from common.messages import AudioChunk, CameraFrame
from services.motion.backends.base import BackendError, call_with_deadline

log = logging.getLogger(__name__)

FRONT_MIC = 3  # ALAudioDevice channel flag: 0 all, 1 left, 2 right, 3 front, 4 rear
TOP_CAMERA = 0
RGB = 11  # kRGBColorSpace
RESOLUTIONS = {"qqvga": 0, "qvga": 1, "vga": 2}


class ALAudioDeviceLike(Protocol):
    def setClientPreferences(self, name: str, sampleRate: int, channels: int, deinterleaved: int) -> Any: ...

    def subscribe(self, name: str) -> Any: ...

    def unsubscribe(self, name: str) -> Any: ...


class ALVideoDeviceLike(Protocol):
    def subscribeCamera(self, name: str, cameraIndex: int, resolution: int, colorSpace: int, fps: int) -> str: ...

    def getImageRemote(self, handle: str) -> Any: ...

    def releaseImage(self, handle: str) -> Any: ...

    def unsubscribe(self, handle: str) -> Any: ...


class BridgeSettings(BaseModel):
    model_config = ConfigDict(extra="forbid")
    naoqi_url: str = Field("tcp://127.0.0.1:9559", description="NAOqi address of the robot (qi URL)")
    audio: bool = Field(True, description="publish the front microphone")
    camera: bool = Field(True, description="publish the top camera")
    sample_rate: int = Field(16000, description="ALAudioDevice rate (16000 or 48000)")
    resolution: str = Field("qvga", pattern="^(qqvga|qvga|vga)$", description="camera resolution: qqvga, qvga or vga")
    fps: int = Field(10, ge=1, le=30, description="camera frames per second")
    call_timeout_s: float = Field(0.5, gt=0, description="deadline of each NAOqi call")
    connect_timeout_s: float = Field(3.0, gt=0, description="deadline of the connect")
    reconnect_s: float = Field(2.0, gt=0, description="retry a lost robot this often")


class AudioBridge:
    """The object ALAudioDevice calls back (``processRemote``); registered as a qi service."""

    NAME = "MedgestAudioBridge"

    def __init__(self, robot: str, sink: Callable[[AudioChunk], None], sample_rate: int = 16000):
        self.robot, self.sink, self.sample_rate = robot, sink, sample_rate
        self.seq = 0
        self.rejected = 0

    def processRemote(self, nbOfChannels: int, nbOfSamplesByChannel: int, timeStamp: Any, inputBuffer: Any) -> None:
        try:
            raw = np.frombuffer(bytes(inputBuffer), dtype="<i2")
            if nbOfChannels < 1 or raw.size != nbOfChannels * nbOfSamplesByChannel or raw.size == 0:
                raise ValueError(f"{raw.size} samples for {nbOfChannels} x {nbOfSamplesByChannel}")
            mono = raw.reshape(nbOfSamplesByChannel, nbOfChannels)[:, 0].copy()
            t0 = float(timeStamp[0]) + float(timeStamp[1]) / 1e6
            chunk = AudioChunk(
                robot=self.robot,
                seq=self.seq,
                t0=t0,
                sample_rate=self.sample_rate,
                samples=mono,
                source="pepper-front-mic",
            )
        except (ValueError, TypeError, IndexError, ValidationError) as exc:
            self.rejected += 1
            log.warning("audio block rejected: %s", str(exc).splitlines()[0])
            return
        self.seq += 1
        self.sink(chunk)


def image_to_frame(robot: str, seq: int, img: Any) -> CameraFrame:
    """ALVideoDevice.getImageRemote's list -> CameraFrame (ValueError when malformed)."""
    if img is None or len(img) < 7:
        raise ValueError("no image")
    w, h, layers, space = int(img[0]), int(img[1]), int(img[2]), int(img[3])
    if layers != 3 or space != RGB:
        raise ValueError(f"expected RGB with 3 layers, got colorspace {space} with {layers}")
    data = np.frombuffer(bytes(img[6]), dtype=np.uint8)
    if data.size != w * h * 3:
        raise ValueError(f"{data.size} bytes for {w}x{h}x3")
    t = float(img[4]) + float(img[5]) / 1e6
    try:
        return CameraFrame(robot=robot, seq=seq, t=t, image=data.reshape(h, w, 3).copy(), source="pepper-top-camera")
    except ValidationError as exc:
        raise ValueError(str(exc).splitlines()[0]) from None


def qi_services(url: str) -> dict[str, Any]:
    """Connect to the robot: {"session", "audio": ALAudioDevice, "video": ALVideoDevice}."""
    from services.motion.backends.naoqi import qi_connect

    session = qi_connect(url)
    return {"session": session, "audio": session.service("ALAudioDevice"), "video": session.service("ALVideoDevice")}


class Bridge:
    """Publishes the robot's microphone and camera until ``stop``; reconnects on silence."""

    def __init__(
        self,
        settings: BridgeSettings,
        robot: str,
        publish_audio: Callable[[AudioChunk], None],
        publish_frame: Callable[[CameraFrame], None],
        factory: Callable[[str], dict[str, Any]] = qi_services,
    ):
        self.s, self.robot = settings, robot
        self.publish_frame = publish_frame
        self.audio = AudioBridge(robot, publish_audio, settings.sample_rate)
        self.factory = factory
        self.frames = 0
        self.rejected_frames = 0
        self.faults = 0

    def _call(self, fn: Callable[..., Any], *args: Any, what: str) -> Any:
        return call_with_deadline(fn, *args, timeout=self.s.call_timeout_s, what=what)

    def _open(self) -> tuple[dict[str, Any], str | None]:
        svc = call_with_deadline(
            self.factory,
            self.s.naoqi_url,
            timeout=self.s.connect_timeout_s,
            what=f"NAOqi connect to {self.s.naoqi_url}",
        )
        handle = None
        if self.s.audio:
            session = svc.get("session")
            if session is not None:
                self._call(session.registerService, AudioBridge.NAME, self.audio, what="registerService")
            self._call(
                svc["audio"].setClientPreferences,
                AudioBridge.NAME,
                self.s.sample_rate,
                FRONT_MIC,
                0,
                what="ALAudioDevice.setClientPreferences",
            )
            self._call(svc["audio"].subscribe, AudioBridge.NAME, what="ALAudioDevice.subscribe")
        if self.s.camera:
            handle = self._call(
                svc["video"].subscribeCamera,
                "medgest",
                TOP_CAMERA,
                RESOLUTIONS[self.s.resolution],
                RGB,
                self.s.fps,
                what="ALVideoDevice.subscribeCamera",
            )
        return svc, handle

    def _close(self, svc: dict[str, Any], handle: str | None) -> None:
        for fn, args, what in (
            (svc["audio"].unsubscribe, (AudioBridge.NAME,), "audio unsubscribe"),
            (svc["video"].unsubscribe, (handle,), "video unsubscribe"),
        ):
            if (what.startswith("audio") and self.s.audio) or (what.startswith("video") and handle):
                try:
                    self._call(fn, *args, what=what)
                except BackendError as exc:
                    log.warning("%s", exc)

    def run(self, stop: threading.Event) -> None:
        while not stop.is_set():
            try:
                svc, handle = self._open()
            except BackendError as exc:
                self.faults += 1
                log.warning("robot bridge: %s (retry in %g s)", exc, self.s.reconnect_s)
                stop.wait(self.s.reconnect_s)
                continue
            log.info("robot bridge connected to %s", self.s.naoqi_url)
            try:
                self._pump(svc, handle, stop)
            except BackendError as exc:
                self.faults += 1
                log.warning("robot bridge: %s; reconnecting", exc)
            finally:
                self._close(svc, handle)

    def _pump(self, svc: dict[str, Any], handle: str | None, stop: threading.Event) -> None:
        period = 1.0 / self.s.fps
        next_t = time.monotonic()
        while not stop.is_set():
            if handle is not None:
                img = self._call(svc["video"].getImageRemote, handle, what="ALVideoDevice.getImageRemote")
                try:
                    frame = image_to_frame(self.robot, self.frames, img)
                except ValueError as exc:
                    self.rejected_frames += 1
                    log.warning("camera image rejected: %s", exc)
                else:
                    self.frames += 1
                    self.publish_frame(frame)
            next_t += period
            stop.wait(max(0.0, next_t - time.monotonic()))


def run_bridge(settings: BridgeSettings, bus: Any, stop: threading.Event) -> None:
    """Service entry (``medgest bridge naoqi``): publish until stopped."""
    from common import keys
    from common.outbox import AsrWatch, outbox_for
    from common.service import StatePublisher

    box = outbox_for(bus)  # audio held across an ASR restart; what is dropped shows in the state
    bridge = Bridge(settings, bus.robot, box.put, lambda m: bus.publish(keys.CAMERA, m))
    StatePublisher(
        bus,
        extra=lambda: {
            "frames": bridge.frames,
            "audio_chunks": bridge.audio.seq,
            "rejected_frames": bridge.rejected_frames,
            "rejected_audio": bridge.audio.rejected,
            "faults": bridge.faults,
            **box.stats(),
        },
    ).start(stop)
    with AsrWatch(bus, bus.robot, box):
        bridge.run(stop)
