"""medgest messages as Foxglove's own schemas, for MCAP files and the Foxglove WebSocket.

Per robot, topics ``/<robot>/...``:

- ``joints`` (foxglove.JointStates): the arbiter's pose from motion/state;
  ``joints_sent``: every frame the arbiter sent (motion/sent), at the time it was sent
- ``figure`` (foxglove.SceneUpdate): the stick figure of the pose, frame ``torso``
- ``transcript``, ``labels``, ``outcomes``, ``commands`` (foxglove.Log): the sentences
  heard, their speech act and classifier, how each ended, the operator commands
- ``camera`` (foxglove.CompressedImage, JPEG): the camera frames
- ``arbiter`` (JSON with a JSON schema): active, estop, executing, queued

``FoxgloveSink`` logs onto a foxglove Context: an MCAP writer (``convert``) or a
WebSocket server (``medgest foxglove serve``) on the same context gets them. The
mapping itself (``messages_for``) is pure.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from apps.console.figure import figure_points
from common.joints import JOINT_NAMES
from common.messages import (
    CameraFrame,
    Label,
    Message,
    MotionCommand,
    MotionState,
    Outcome,
    Trajectory,
    Utterance,
)

log = logging.getLogger(__name__)
ARBITER_SCHEMA = {
    "type": "object",
    "title": "medgest.Arbiter",
    "properties": {
        "active": {"type": "boolean"},
        "estop": {"type": "boolean"},
        "executing": {"type": "string"},
        "queued": {"type": "integer"},
        "backend": {"type": "string"},
    },
}
Logged = tuple[str, Any, int]  #: (topic, foxglove message or JSON dict, log time ns)


def _ts(t: float) -> Any:
    from foxglove.messages import Timestamp

    sec = int(t)
    return Timestamp(sec=sec, nsec=int(round((t - sec) * 1e9)) % 1_000_000_000)


def _joints(angles: np.ndarray, t: float) -> Any:
    from foxglove.messages import JointState, JointStates

    return JointStates(
        timestamp=_ts(t), joints=[JointState(name=n, position=float(a)) for n, a in zip(JOINT_NAMES, angles)]
    )


def _log(t: float, level: str, name: str, text: str) -> Any:
    from foxglove.messages import Log, LogLevel

    return Log(timestamp=_ts(t), level=getattr(LogLevel, level), message=text, name=name)


def _figure(pose: np.ndarray, t: float) -> Any:
    from foxglove.messages import Color, LinePrimitive, LinePrimitiveLineType, Point3, SceneEntity, SceneUpdate

    lines = [
        LinePrimitive(
            type=LinePrimitiveLineType.LineStrip,
            thickness=0.02,
            points=[Point3(x=p[0], y=p[1], z=p[2]) for p in pts],
            color=Color(r=0.75, g=0.22, b=0.17, a=1) if name == "Larm" else Color(r=0.18, g=0.36, b=0.54, a=1),
        )
        for name, pts in figure_points(pose).items()
    ]
    return SceneUpdate(entities=[SceneEntity(timestamp=_ts(t), frame_id="torso", id="pepper", lines=lines)])


def messages_for(msg: Message, t_ns: int, encode_jpeg: Callable[[np.ndarray], bytes]) -> list[Logged]:
    """What one medgest message becomes in Foxglove (nothing for audio and the rest)."""
    r = f"/{msg.robot}"
    t = t_ns / 1e9
    if isinstance(msg, MotionState):
        arbiter = {
            "active": msg.active,
            "estop": msg.estop,
            "executing": msg.executing or "",
            "queued": len(msg.queued),
            "backend": msg.backend,
        }
        return [
            (f"{r}/joints", _joints(msg.pose, t), t_ns),
            (f"{r}/figure", _figure(msg.pose, t), t_ns),
            (f"{r}/arbiter", arbiter, t_ns),
        ]
    if isinstance(msg, Trajectory) and "t_start" in msg.info:  # motion/sent: the frames as they went out
        start = float(msg.info["t_start"])
        return [
            (f"{r}/joints_sent", _joints(a, start + dt), int((start + dt) * 1e9))
            for dt, a in zip(msg.times, msg.angles)
        ]
    if isinstance(msg, Utterance):
        return [(f"{r}/transcript", _log(t, "Info", "asr", f"[{msg.utterance_id}] {msg.text}"), t_ns)]
    if isinstance(msg, Label):
        text = f"[{msg.utterance_id}] {msg.label.value} {msg.confidence:.2f} ({msg.backend}) {msg.text}".rstrip()
        return [(f"{r}/labels", _log(t, "Info", "gsd", text), t_ns)]
    if isinstance(msg, Outcome):
        level = "Info" if msg.status == "executed" else "Warning"
        parts = [f"[{msg.utterance_id}] {msg.status}", f"via {msg.source}" if msg.source else "", msg.reason]
        if msg.latency_ms is not None:
            parts.append(f"{msg.latency_ms:.0f} ms")
        return [(f"{r}/outcomes", _log(t, level, "motion", " ".join(p for p in parts if p)), t_ns)]
    if isinstance(msg, MotionCommand):
        level = "Warning" if msg.command == "estop" else "Info"
        return [(f"{r}/commands", _log(t, level, "operator", f"{msg.command} ({msg.reason})"), t_ns)]
    if isinstance(msg, CameraFrame):
        from foxglove.messages import CompressedImage

        img = CompressedImage(timestamp=_ts(msg.t), frame_id="camera", data=encode_jpeg(msg.image), format="jpeg")
        return [(f"{r}/camera", img, t_ns)]
    return []


class FoxgloveSink:
    """Logs medgest messages onto the channels of one foxglove Context, made as topics appear."""

    def __init__(self, context: Any, encode_jpeg: Callable[[np.ndarray], bytes]):
        self.context = context
        self.encode_jpeg = encode_jpeg
        self._channels: dict[str, Any] = {}
        self.count = 0

    def _channel(self, topic: str, sample: Any) -> Any:
        ch = self._channels.get(topic)
        if ch is None:
            if isinstance(sample, dict):
                from foxglove import Channel

                ch = Channel(topic, schema=ARBITER_SCHEMA, message_encoding="json", context=self.context)
            else:
                import foxglove.channels as channels

                ch = getattr(channels, f"{type(sample).__name__}Channel")(topic, context=self.context)
            self._channels[topic] = ch
        return ch

    def write(self, msg: Message, t_ns: int) -> int:
        out = messages_for(msg, t_ns, self.encode_jpeg)
        for topic, m, when in out:
            ch = self._channel(topic, m)
            ch.log(json.dumps(m).encode() if isinstance(m, dict) else m, log_time=when)
        self.count += len(out)
        return len(out)


def convert(src: str | Path, out: str | Path, encode_jpeg: Callable[[np.ndarray], bytes]) -> tuple[int, int, int]:
    """Write the Foxglove form of recording ``src`` into ``out``: (messages read, written, undecodable)."""
    import foxglove

    from apps.console.replay import load

    entries, skipped = load(src)
    ctx = foxglove.Context()
    writer = foxglove.open_mcap(str(out), allow_overwrite=True, context=ctx)
    sink = FoxgloveSink(ctx, encode_jpeg)
    try:
        for e in entries:
            sink.write(e.msg, int(e.wall * 1e9))
    finally:
        writer.close()
    log.info("%s: %d messages -> %d Foxglove messages in %s", src, len(entries), sink.count, out)
    return len(entries), sink.count, skipped
