"""Foxglove: a converted recording has a schema on every channel and decodes with it;
the live bridge advertises the topics over the Foxglove WebSocket protocol."""

from __future__ import annotations

import asyncio
import json
import threading
import time

import numpy as np
import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.reader import make_reader

from apps.cli import main
from apps.console.app import jpeg
from apps.console.foxglove import convert
from common import keys
from common.codec import encode
from common.joints import REST_POSE
from common.messages import CameraFrame, MotionCommand, Trajectory
from common.recording import McapRecorder, read
from tests.console.helpers import label, outcome, state, utterance
from tests.console.test_replay import RECORDINGS


@pytest.fixture
def recording(tmp_path):
    """Every kind of message the Foxglove form carries, plus the committed utterances."""
    t = time.time_ns()
    out = tmp_path / "in.mcap"
    sent = Trajectory(
        robot="pepper1",
        utterance_id="u1",
        source="mimic",
        times=np.array([0.0, 0.02, 0.04]),
        angles=np.tile(REST_POSE, (3, 1)),
        info={"t_start": t / 1e9},
    )
    img = np.zeros((48, 64, 3), np.uint8)
    img[:, :32] = 200
    with McapRecorder(out) as rec:
        for m in read(RECORDINGS / "utterances.mcap"):
            rec.add(m.key, m.payload, t)
        for i, (stream, msg) in enumerate(
            [
                (keys.UTTERANCE, utterance("u1", "Take a deep breath in for me")),
                (keys.LABEL, label("u1", "INSTRUCTION")),
                (keys.MOTION_STATE, state(active=True)),
                (keys.MOTION_SENT, sent),
                (keys.MOTION_OUTCOME, outcome("u1", "dropped", reason="estop active")),
                (keys.MOTION_COMMAND, MotionCommand(robot="pepper1", command="estop", reason="console")),
                (keys.CAMERA, CameraFrame(robot="pepper1", seq=0, t=t / 1e9, image=img)),
            ]
        ):
            rec.add(keys.key("pepper1", stream), encode(msg), t + (i + 1) * 1_000_000)
    return out


def _decoder(schema):
    fds = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
    pool = descriptor_pool.DescriptorPool()
    for f in fds.file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))


def test_every_channel_has_a_schema_foxglove_decodes(recording, tmp_path):
    out = tmp_path / "fox.mcap"
    n_in, n_out, bad = convert(recording, out, jpeg)
    assert bad == 0 and n_out > n_in
    seen: dict[str, list] = {}
    with open(out, "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        assert summary is not None and summary.channels
        for ch in summary.channels.values():
            schema = summary.schemas.get(ch.schema_id)
            assert schema is not None and schema.data, f"{ch.topic} has no schema"
            assert (ch.message_encoding, schema.encoding) in (("protobuf", "protobuf"), ("json", "jsonschema"))
        for schema, channel, message in reader.iter_messages():
            if schema.encoding == "protobuf":
                seen.setdefault(channel.topic, []).append(_decoder(schema).FromString(message.data))
            else:
                seen.setdefault(channel.topic, []).append(json.loads(message.data))
    topics = {
        "/pepper1/joints": "foxglove.JointStates",
        "/pepper1/joints_sent": "foxglove.JointStates",
        "/pepper1/figure": "foxglove.SceneUpdate",
        "/pepper1/transcript": "foxglove.Log",
        "/pepper1/labels": "foxglove.Log",
        "/pepper1/outcomes": "foxglove.Log",
        "/pepper1/commands": "foxglove.Log",
        "/pepper1/camera": "foxglove.CompressedImage",
        "/pepper1/arbiter": "medgest.Arbiter",
    }
    names = {ch.topic: summary.schemas[ch.schema_id].name for ch in summary.channels.values()}
    assert names == topics
    assert [j.name for j in seen["/pepper1/joints"][0].joints][:2] == ["HeadYaw", "HeadPitch"]
    assert seen["/pepper1/joints"][0].joints[2].position == pytest.approx(REST_POSE[2])
    assert len(seen["/pepper1/joints_sent"]) == 3
    assert any("Take a deep breath in for me" in m.message for m in seen["/pepper1/transcript"])
    assert "INSTRUCTION" in seen["/pepper1/labels"][0].message
    assert "estop active" in seen["/pepper1/outcomes"][0].message
    assert seen["/pepper1/camera"][0].format == "jpeg" and seen["/pepper1/camera"][0].data[:2] == b"\xff\xd8"
    assert seen["/pepper1/arbiter"][0] == {
        "active": True,
        "estop": False,
        "executing": "",
        "queued": 0,
        "backend": "record",
    }


def test_convert_command_and_its_errors(recording, tmp_path, capsys):
    assert main(["foxglove", "convert", str(recording), "--out", str(tmp_path / "o.mcap")]) == 0
    assert "Foxglove messages" in capsys.readouterr().out
    assert main(["foxglove", "convert", str(recording), "--out", str(recording)]) == 2
    assert main(["foxglove", "convert", str(tmp_path / "none.mcap"), "--out", str(tmp_path / "o.mcap")]) == 2
    assert main(["foxglove", "serve", "--host", "0.0.0.0"]) == 2
    err = capsys.readouterr().err
    assert "must not be the recording" in err and "no such file" in err and "loopback only" in err


def test_the_live_bridge_advertises_over_the_foxglove_websocket(bus_pair):
    import foxglove
    import websockets
    from websockets.typing import Subprotocol

    from apps.console.foxglove import FoxgloveSink
    from apps.console.foxglove_live import FoxgloveBridge
    from tests.conftest import wait_matched

    a, b = bus_pair
    ctx = foxglove.Context()
    server = foxglove.start_server(host="127.0.0.1", port=0, context=ctx)
    try:
        FoxgloveBridge(b, ["pepper1"], FoxgloveSink(ctx, jpeg)).start()
        wait_matched(a, keys.key("pepper1", keys.MOTION_STATE))
        stop = threading.Event()

        img = np.zeros((48, 64, 3), np.uint8)

        def publish() -> None:
            seq = 0
            while not stop.wait(0.05):
                a.publish(keys.MOTION_STATE, state())
                a.publish(keys.CAMERA, CameraFrame(robot="pepper1", seq=seq, t=time.time(), image=img))
                seq += 1

        th = threading.Thread(target=publish, daemon=True)
        th.start()

        async def advertised() -> set[str]:
            url = f"ws://127.0.0.1:{server.port}"
            async with websockets.connect(url, subprotocols=[Subprotocol("foxglove.sdk.v1")]) as ws:
                topics: set[str] = set()
                while not {"/pepper1/joints", "/pepper1/figure", "/pepper1/arbiter", "/pepper1/camera"} <= topics:
                    msg = await asyncio.wait_for(ws.recv(), 10)
                    if isinstance(msg, str) and json.loads(msg).get("op") == "advertise":
                        topics |= {c["topic"] for c in json.loads(msg)["channels"]}
                return topics

        try:
            topics = asyncio.run(advertised())
        finally:
            stop.set()
            th.join(2)
        assert {"/pepper1/joints", "/pepper1/figure", "/pepper1/arbiter", "/pepper1/camera"} <= topics
    finally:
        server.stop()


def test_the_layout_names_only_topics_the_conversion_writes(recording, tmp_path):
    import re
    from pathlib import Path

    layout = json.loads((Path(__file__).parents[2] / "apps/console/foxglove-layout.json").read_text())
    text = json.dumps(layout["configById"])
    named = set(re.findall(r"/pepper1/[a-z_]+", text))
    out = tmp_path / "fox.mcap"
    convert(recording, out, jpeg)
    with open(out, "rb") as fh:
        written = {ch.topic for ch in make_reader(fh).get_summary().channels.values()}
    assert named and named <= written

    def panels(node):
        return [node] if isinstance(node, str) else [*panels(node["first"]), *panels(node["second"])]

    assert sorted(panels(layout["layout"])) == sorted(layout["configById"])


def test_record_with_foxglove_writes_both_files(endpoint, tmp_path):
    from common.bus import Bus, TransportConfig

    raw, fox = tmp_path / "raw.mcap", tmp_path / "fox.mcap"
    with Bus(TransportConfig(listen=[endpoint]), "test") as bus:
        stop = threading.Event()

        def publish() -> None:
            while not stop.wait(0.05):
                bus.publish(keys.MOTION_STATE, state(active=False))

        th = threading.Thread(target=publish, daemon=True)
        th.start()
        try:
            argv = ["record", "--connect", endpoint, "--out", str(raw), "--foxglove", str(fox), "--duration", "2"]
            assert main(argv) == 0
        finally:
            stop.set()
            th.join(2)
    assert any(m.key.endswith("/motion/state") for m in read(raw))
    with open(fox, "rb") as fh:
        topics = {ch.topic for ch in make_reader(fh).get_summary().channels.values()}
    assert {"/pepper1/joints", "/pepper1/figure", "/pepper1/arbiter"} <= topics
    assert main(["record", "--out", str(raw), "--foxglove", str(raw), "--duration", "0"]) == 2
