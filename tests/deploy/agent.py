"""A scriptable bus endpoint for the multi-host tests: ``python -m tests.deploy.agent``.

Takes the same transport flags and ``--settings`` host file as every service, opens
a Bus, then reads JSON commands on stdin and writes JSON events on stdout, so a test
can play a host inside a network namespace. Commands (``op``):
  sub {stream, robot}            subscribe (typed, with the Bus's rejection counting)
  sub_plain {stream, robot}      a plain subscriber (no history/recovery), for comparison
  pub {stream, i}                publish message number i of that stream
  series {stream, n, period, start}  publish n messages, one per period (a thread)
  raw {stream, hex}              publish bytes as they are
  say {i, text, seconds, pose}   asr (and mimic) of a robot host: an utterance with speech-like audio of
                                 that length, after a mimic trajectory holding pose (12 angles) if given
  matched {stream, robot, timeout}  wait for a subscriber of that key
  alive {timeout}               the services alive on the bus, per robot
  announce / presence {services} declare this agent's token / report services coming and going
  counters / links / quit
Events (``ev``): ready, error, recv {stream, id, stamp}, recv_plain {stream}, sent {stream, i}, said {id},
series_done, matched {ok}, alive {robots}, announced, presence {service, up}, counters {counters},
links {routers, peers}. Every event has ``t``, the agent's wall time when it happened.
"""

from __future__ import annotations

import argparse
import json
import sys
import threading
import time

from common import keys
from common.bus import Bus, add_transport_args, has_subscribers, transport_from_args
from common.cliargs import add_settings_args
from common.messages import (
    AudioChunk,
    CameraFrame,
    Label,
    Message,
    MotionCommand,
    MotionState,
    Outcome,
    Trajectory,
    Utterance,
)
from common.settings import read_host_file
from tests.deploy import helpers as h

MODELS: dict[str, type[Message]] = {
    keys.UTTERANCE: Utterance,
    keys.LABEL: Label,
    keys.MIMIC_TRAJECTORY: Trajectory,
    keys.SGEN_TRAJECTORY: Trajectory,
    keys.MOTION_COMMAND: MotionCommand,
    keys.AUDIO: AudioChunk,
    keys.CAMERA: CameraFrame,
    keys.MOTION_OUTCOME: Outcome,
    keys.MOTION_STATE: MotionState,
    keys.MOTION_SENT: Trajectory,
}
_out = threading.Lock()
_presence = None  #: kept alive while the agent runs


def emit(**ev) -> None:
    ev["t"] = time.time()
    with _out:
        sys.stdout.write(json.dumps(ev) + "\n")
        sys.stdout.flush()


def make(stream: str, i: int, robot: str):
    uid = f"{robot}-u{i:04d}"
    return {
        keys.UTTERANCE: lambda: h.utterance(i, robot),
        keys.LABEL: lambda: h.label(uid, robot),
        keys.MIMIC_TRAJECTORY: lambda: h.trajectory(uid, "mimic", robot),
        keys.SGEN_TRAJECTORY: lambda: h.trajectory(uid, "sgen", robot),
        keys.MOTION_COMMAND: lambda: h.command("activate", robot),
        keys.AUDIO: lambda: h.audio(i, robot),
        keys.CAMERA: lambda: h.frame(i, robot),
    }[stream]()


def ident(msg) -> str | int:
    return getattr(msg, "utterance_id", None) or getattr(msg, "seq", None) or getattr(msg, "command", "")


def details(msg) -> dict:
    """What a test may want beside the id: a label's act and backend, an outcome's status."""
    if isinstance(msg, Label):
        return {"label": msg.label.value, "backend": msg.backend}
    if isinstance(msg, Outcome):
        return {"status": msg.status, "reason": msg.reason, "source": msg.source}
    if isinstance(msg, MotionState):
        return {
            "rejected": int(msg.counters.get("rejected", 0)),
            "executing": msg.executing,
            "upstream_lost": int(msg.counters.get("upstream_lost", 0)),
            "pose": [round(float(a), 5) for a in msg.pose],
        }
    if isinstance(msg, Utterance):
        return {"seq": msg.seq, "text": msg.text}
    return {}


def handle(bus: Bus, cmd: dict, robot: str) -> bool:
    op = cmd["op"]
    if op == "sub":
        stream = cmd["stream"]
        bus.subscribe(
            stream,
            MODELS[stream],
            lambda m: emit(ev="recv", stream=stream, id=ident(m), robot=m.robot, stamp=m.stamp, **details(m)),
            robot=cmd.get("robot"),
        )
    elif op == "sub_plain":  # a plain zenoh subscriber beside the Bus's: no history, no recovery
        stream = cmd["stream"]
        bus.subscribe_raw(keys.key(cmd.get("robot") or robot, stream), lambda s: emit(ev="recv_plain", stream=stream))
    elif op == "pub":
        bus.publish(cmd["stream"], make(cmd["stream"], cmd.get("i", 0), robot))
        emit(ev="sent", stream=cmd["stream"], i=cmd.get("i", 0))
    elif op == "series":

        def series() -> None:
            for i in range(cmd.get("start", 0), cmd.get("start", 0) + cmd["n"]):
                bus.publish(cmd["stream"], make(cmd["stream"], i, robot))
                emit(ev="sent", stream=cmd["stream"], i=i, t=time.time())
                time.sleep(cmd.get("period", 0.1))
            emit(ev="series_done")

        threading.Thread(target=series, daemon=True).start()
    elif op == "say":
        i, seconds = cmd["i"], cmd.get("seconds", 2.0)
        utt = h.spoken(i, cmd["text"], seconds, robot)
        if cmd.get("pose") is not None:
            bus.publish(keys.MIMIC_TRAJECTORY, h.hold(utt.utterance_id, cmd["pose"], seconds, robot))
        bus.publish(keys.UTTERANCE, utt)
        emit(ev="said", id=utt.utterance_id)
    elif op == "raw":
        bus.publish_raw(keys.key(robot, cmd["stream"]), bytes.fromhex(cmd["hex"]))
        emit(ev="sent", stream=cmd["stream"], i=-1)
    elif op == "matched":
        pub = bus.session.declare_publisher(keys.key(cmd.get("robot") or robot, cmd["stream"]))
        deadline = time.monotonic() + cmd.get("timeout", 5.0)
        while not has_subscribers(pub) and time.monotonic() < deadline:
            time.sleep(0.01)
        emit(ev="matched", ok=has_subscribers(pub))
        pub.undeclare()
    elif op == "alive":
        from common.presence import alive_services

        emit(ev="alive", robots=alive_services(bus, cmd.get("timeout", 1.0)))
    elif op == "announce":
        bus.announce()
        emit(ev="announced")
    elif op == "presence":  # report when the named services come and go
        from common.presence import Presence

        global _presence
        _presence = Presence(
            bus, cmd["services"], on_change=lambda svc, up: emit(ev="presence", service=svc, up=up)
        ).start()
    elif op == "counters":
        emit(ev="counters", counters=bus.snapshot())
    elif op == "links":
        emit(
            ev="links", routers=len(list(bus.session.info.routers_zid())), peers=len(list(bus.session.info.peers_zid()))
        )
    elif op == "quit":
        return False
    return True


def main() -> int:
    p = argparse.ArgumentParser(prog="python -m tests.deploy.agent")
    add_transport_args(p)
    add_settings_args(p)
    p.add_argument("--name", default="agent")
    args = p.parse_args()
    try:
        t = transport_from_args(args, read_host_file(args.settings).get("transport"))
        bus = Bus(t, args.name).__enter__()
    except Exception as exc:
        emit(ev="error", msg=str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
        return 1
    robot = t.robot if t.robot != keys.ANY_ROBOT else "pepper1"
    emit(ev="ready")
    try:
        for line in sys.stdin:
            if line.strip() and not handle(bus, json.loads(line), robot):
                break
    finally:
        bus.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
