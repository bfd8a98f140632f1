"""``medgest bridge camera FILE|DEVICE``: publish frames as CameraFrame on keys.CAMERA.

Frame i of a file gets t = start + i / fps and is sent at that wall-clock time
(so several publishers started with the same --start-at share one clock); frames
from a device get their capture time. --loop repeats a file (the index keeps
counting, so t keeps increasing) until --duration or a signal.
"""

from __future__ import annotations

import logging
import threading
import time

from common import keys
from common.bus import Bus, TransportConfig
from common.messages import CameraFrame
from services.mimic.frames import Source

log = logging.getLogger(__name__)


def publish(
    src: Source,
    bus: Bus,
    stop: threading.Event,
    fps: float | None = None,
    loop: bool = False,
    start_at: float | None = None,
    width: int | None = None,
    duration: float | None = None,
) -> int:
    """Publish until the clip ends (or --duration / stop); returns frames sent."""
    rate = fps or src.fps
    start = time.time() if start_at is None else start_at
    if start > time.time():
        log.info("waiting %.2f s for the start time", start - time.time())
        if stop.wait(start - time.time()):
            return 0
    sent = 0
    index = 0
    while not stop.is_set():
        for rgb in src.frames(width):
            t = time.time() if src.is_device else start + index / rate
            if duration is not None and t - start >= duration:
                return sent
            delay = t - time.time()
            if delay > 0 and stop.wait(delay):
                return sent
            bus.publish(keys.CAMERA, CameraFrame(robot=bus.robot, seq=index, t=t, image=rgb, source=src.name))
            sent += 1
            index += 1
            if stop.is_set():
                return sent
        if not (loop and src.rewind()):
            break
    return sent


def run_camera(src: Source, transport: TransportConfig, stop: threading.Event, **kw) -> int:
    with Bus(transport, "camera") as bus:
        bus.announce()
        n = publish(src, bus, stop, **kw)
    log.info("camera: %d frames sent", n)
    return n
