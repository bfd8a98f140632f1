"""``medgest foxglove serve``: the live bus over the Foxglove WebSocket protocol.

Reads the same streams as the console (apps/console/live.py) for each followed robot
and logs them in Foxglove's schemas (apps/console/foxglove.py) to a foxglove-sdk
WebSocket server. Read-only: the server offers no publish or service capability,
so nothing reaches the bus from Foxglove. Loopback only (the protocol has no login):
reach it from another machine through an SSH tunnel. Camera frames are encoded at
``camera_fps`` at most; the others are dropped, never queued.
"""

from __future__ import annotations

import logging
import threading
import time
from typing import Any

import zenoh

from apps.console.foxglove import FoxgloveSink
from apps.console.live import STREAMS, FrameGate
from common import keys
from common.bus import Bus
from common.codec import DecodeError, decode
from common.messages import CameraFrame, Message

log = logging.getLogger(__name__)


class FoxgloveBridge:
    def __init__(self, bus: Bus, robots: list[str], sink: FoxgloveSink, camera_fps: float = 5.0):
        self.bus, self.robots, self.sink = bus, robots, sink
        self.frames = FrameGate(camera_fps)

    def start(self) -> FoxgloveBridge:
        for robot in self.robots:
            for stream, model in STREAMS:
                if stream != keys.CAMERA:
                    self.bus.subscribe(stream, model, self._on_msg, robot=robot)
            self.bus.subscribe_raw(keys.key(robot, keys.CAMERA), self._on_frame(robot))
        return self

    def _on_msg(self, msg: Message) -> None:
        self.sink.write(msg, time.time_ns())

    def _on_frame(self, robot: str):
        def on_sample(sample: zenoh.Sample) -> None:
            if not self.frames.admit(robot):
                return  # dropped before it is decoded
            try:
                msg = decode(sample.payload.to_bytes(), CameraFrame)
            except DecodeError as exc:
                self.bus.reject(keys.CAMERA, str(exc))
                return
            if msg.robot == robot:
                self._on_msg(msg)

        return on_sample


def serve(bus: Bus, robots: list[str], host: str, port: int, stop: threading.Event, say: Any) -> None:
    import foxglove

    from apps.console.app import jpeg

    ctx = foxglove.Context()
    server = foxglove.start_server(name="medgest", host=host, port=port, context=ctx)
    try:
        FoxgloveBridge(bus, robots, FoxgloveSink(ctx, jpeg)).start()
        say(f"medgest foxglove: ws://{host}:{server.port} (open it in Foxglove: Open connection, Foxglove WebSocket)")
        stop.wait()
    finally:
        server.stop()
