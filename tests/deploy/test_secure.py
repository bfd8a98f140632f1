"""Mutual TLS and access control on loopback: who may connect, publish and read."""

from __future__ import annotations

import json
import time

import pytest
import zenoh
from pydantic import ValidationError

from common import keys
from common.bus import Bus, TransportConfig, zenoh_config
from common.codec import encode
from common.messages import (
    AudioChunk,
    CameraFrame,
    Label,
    MotionCommand,
    Trajectory,
    Utterance,
)
from common.secure import ROLES, AclHost, acl_json
from tests.conftest import Collector, wait_matched
from tests.deploy import helpers as h
from tests.deploy.conftest import tls_for

ABSENCE_S = 0.5  # after a positive control arrived, how long a forbidden sample gets to show up


def raw_client(endpoint: str, tls: dict | None, protocols: list[str] | None = None, mode: str = "client"):
    """A zenoh session configured by hand (a rogue does not use our Bus)."""
    c = zenoh.Config()
    c.insert_json5("mode", json.dumps(mode))
    c.insert_json5("scouting/multicast/enabled", "false")
    c.insert_json5("connect/endpoints", json.dumps([endpoint]))
    if mode == "peer":
        c.insert_json5("connect/timeout_ms", "1000")
    if tls is not None:
        c.insert_json5("transport/link/tls", json.dumps(tls))
    return zenoh.open(c)


def test_authorised_hosts_talk_over_mutual_tls(site):
    robot, gpu = site.host("robot-pepper1", "asr"), site.host("gpu-pc", "gsd", robot="*")
    got, labels = Collector(), Collector()
    gpu.subscribe(keys.UTTERANCE, Utterance, got)
    robot.subscribe(keys.LABEL, Label, labels)
    wait_matched(robot, keys.key("pepper1", keys.UTTERANCE))
    robot.publish(keys.UTTERANCE, h.utterance(0))
    assert [u.utterance_id for u in got.wait_for(1)] == ["pepper1-u0000"]
    wait_matched(gpu, keys.key("pepper1", keys.LABEL))
    gpu.publish(keys.LABEL, h.label("pepper1-u0000"))
    assert [m.utterance_id for m in labels.wait_for(1)] == ["pepper1-u0000"]


@pytest.mark.parametrize("who", ["no certificate", "plain tcp", "certificate of another CA"])
def test_a_peer_without_a_valid_certificate_cannot_connect(site, certs, rogue_certs, who):
    port = site.endpoint.rsplit(":", 1)[1]
    if who == "no certificate":
        args = (site.endpoint, {"root_ca_certificate": str(certs / "ca.crt")})
    elif who == "plain tcp":
        args = (f"tcp/127.0.0.1:{port}", None)
    else:
        r = rogue_certs
        args = (
            site.endpoint,
            {
                "root_ca_certificate": str(certs / "ca.crt"),
                "enable_mtls": True,
                "connect_certificate": str(r / "robot-pepper1.crt"),
                "connect_private_key": str(r / "robot-pepper1.key"),
            },
        )
    with pytest.raises(zenoh.ZError, match="Unable to connect"):
        raw_client(*args)


def test_a_rogue_peer_gets_nothing_and_sends_nothing(site, certs):
    """As a peer it opens a session anyway, but no link comes up: its command and
    its subscription to sentences reach nobody."""
    robot = site.host("robot-pepper1", "motion")
    gpu = site.host("gpu-pc", "gsd", robot="*")
    no_cert = {"root_ca_certificate": str(certs / "ca.crt")}
    rogue = raw_client(site.endpoint, no_cert, mode="peer")
    ear = raw_client(site.endpoint, no_cert, mode="peer")  # apart, so rogue's own puts are not heard
    try:
        heard: list = []
        ear.declare_subscriber("medgest/**", lambda s: heard.append(s))
        cmds, got = Collector(), Collector()
        robot.subscribe(keys.MOTION_COMMAND, MotionCommand, cmds)
        gpu.subscribe(keys.UTTERANCE, Utterance, got)
        rogue.put(keys.key("pepper1", keys.MOTION_COMMAND), encode(h.command("activate")))
        wait_matched(robot, keys.key("pepper1", keys.UTTERANCE))
        robot.publish(keys.UTTERANCE, h.utterance(1))
        assert got.wait_for(1)
        time.sleep(ABSENCE_S)
        for r in (rogue, ear):
            assert list(r.info.routers_zid()) == [] and list(r.info.peers_zid()) == []
        assert heard == [] and cmds.items == []
    finally:
        rogue.close()
        ear.close()


def test_acl_denies_a_credentialed_stranger_everything(site):
    robot = site.host("robot-pepper1", "motion")
    gpu = site.host("gpu-pc", "gsd", robot="*")
    intruder = site.host("intruder", "x")
    heard = Collector()
    intruder.subscribe(keys.UTTERANCE, Utterance, heard)
    intruder.subscribe(keys.AUDIO, AudioChunk, heard)
    intruder.subscribe_raw("medgest/**", heard)
    cmds, got = Collector(), Collector()
    robot.subscribe(keys.MOTION_COMMAND, MotionCommand, cmds)
    gpu.subscribe(keys.UTTERANCE, Utterance, got)
    intruder.publish(keys.MOTION_COMMAND, h.command("activate"))
    intruder.publish(keys.UTTERANCE, h.utterance(99))
    wait_matched(robot, keys.key("pepper1", keys.UTTERANCE))
    robot.publish(keys.AUDIO, h.audio(0))
    robot.publish(keys.UTTERANCE, h.utterance(1))
    assert [u.utterance_id for u in got.wait_for(1)] == ["pepper1-u0001"]
    time.sleep(ABSENCE_S)
    assert cmds.items == []
    # what it hears is only its own puts, delivered inside its own session
    assert all(
        "u0099" in bytes(s.payload.to_bytes()).decode("latin1")
        or "activate" in bytes(s.payload.to_bytes()).decode("latin1")
        for s in heard.items
        if hasattr(s, "payload")
    )
    assert not [m for m in heard.items if isinstance(m, (Utterance, AudioChunk)) and m.seq != 99]


def test_a_stranger_cannot_pull_the_history_either(site):
    """The publisher's cache answers a late joiner with the right role, not a stranger."""
    robot = site.host("robot-pepper1", "asr")
    first = Collector()
    site.host("gpu-pc", "gsd", robot="*").subscribe(keys.UTTERANCE, Utterance, first, robot="*")
    wait_matched(robot, keys.key("pepper1", keys.UTTERANCE))
    robot.publish(keys.UTTERANCE, h.utterance(7))
    assert first.wait_for(1)  # now it is in the cache
    stolen, late = Collector(), Collector()
    site.host("intruder", "x", robot="*").subscribe(keys.UTTERANCE, Utterance, stolen, robot="*")
    site.host("gpu-pc", "gsd", robot="*").subscribe(keys.UTTERANCE, Utterance, late, robot="*")
    assert [u.utterance_id for u in late.wait_for(1)] == ["pepper1-u0007"]
    time.sleep(ABSENCE_S)
    assert stolen.items == []


def test_acl_keeps_the_gpu_pc_to_its_role(site):
    """gpu-pc may read sentences and publish labels and sgen trajectories, but not
    publish mimic trajectories or motion commands, nor read audio or camera frames."""
    robot = site.host("robot-pepper1", "motion")
    gpu = site.host("gpu-pc", "gsd", robot="*")
    cmds, trajs, labels = Collector(), Collector(), Collector()
    robot.subscribe(keys.MOTION_COMMAND, MotionCommand, cmds)
    robot.subscribe(keys.MIMIC_TRAJECTORY, Trajectory, trajs)
    robot.subscribe(keys.LABEL, Label, labels)
    leaked = Collector()
    gpu.subscribe(keys.AUDIO, AudioChunk, leaked)
    gpu.subscribe(keys.CAMERA, CameraFrame, leaked)
    gpu_sees = Collector()
    gpu.subscribe(keys.UTTERANCE, Utterance, gpu_sees)
    wait_matched(gpu, keys.key("pepper1", keys.LABEL))
    # forbidden first, then an allowed label on the same link: the label arriving
    # means the forbidden ones went before it and were dropped by the router
    gpu.publish(keys.MOTION_COMMAND, h.command("activate"))
    gpu.publish(keys.MIMIC_TRAJECTORY, h.trajectory("pepper1-u0001", "mimic"))
    gpu.publish(keys.LABEL, h.label("pepper1-u0001"))
    assert labels.wait_for(1)
    wait_matched(robot, keys.key("pepper1", keys.UTTERANCE))
    robot.publish(keys.AUDIO, h.audio(0))
    robot.publish(keys.CAMERA, h.frame(0))
    robot.publish(keys.UTTERANCE, h.utterance(2))
    assert gpu_sees.wait_for(1)
    time.sleep(ABSENCE_S)
    assert cmds.items == [] and trajs.items == [] and leaked.items == []


def test_acl_keeps_a_robot_host_to_its_own_robot(site):
    robot1 = site.host("robot-pepper1", "asr")
    gpu = site.host("gpu-pc", "gsd", robot="*")
    got = Collector()
    gpu.subscribe(keys.UTTERANCE, Utterance, got)
    wait_matched(robot1, keys.key("pepper1", keys.UTTERANCE))
    robot1.publish(keys.UTTERANCE, h.utterance(5, robot="pepper2"))
    robot1.publish(keys.UTTERANCE, h.utterance(6, robot="pepper1"))
    assert [u.robot for u in got.wait_for(1)] == ["pepper1"]
    time.sleep(ABSENCE_S)
    assert [u.robot for u in got.items] == ["pepper1"]


def test_one_gpu_pc_serves_two_robots_that_cannot_read_each_other(site):
    r1 = site.host("robot-pepper1", "asr", robot="pepper1")
    r2 = site.host("robot-pepper2", "asr", robot="pepper2")
    gpu = site.host("gpu-pc", "gsd", robot="*")
    heard, l1, l2, spy = Collector(), Collector(), Collector(), Collector()
    gpu.subscribe(keys.UTTERANCE, Utterance, heard, robot="*")
    r1.subscribe(keys.LABEL, Label, l1)
    r2.subscribe(keys.LABEL, Label, l2)
    r2.subscribe(keys.UTTERANCE, Utterance, spy, robot="pepper1")  # a robot host reading another's
    wait_matched(r1, keys.key("pepper1", keys.UTTERANCE))
    wait_matched(r2, keys.key("pepper2", keys.UTTERANCE))
    r1.publish(keys.UTTERANCE, h.utterance(1, robot="pepper1"))
    r2.publish(keys.UTTERANCE, h.utterance(2, robot="pepper2"))
    assert sorted(u.robot for u in heard.wait_for(2)) == ["pepper1", "pepper2"]
    for u in heard.items:  # the classifier answers each robot on its own key
        gpu.publish(keys.LABEL, h.label(u.utterance_id, robot=u.robot))
    assert [m.robot for m in l1.wait_for(1)] == ["pepper1"]
    assert [m.robot for m in l2.wait_for(1)] == ["pepper2"]
    time.sleep(ABSENCE_S)
    assert spy.items == [] and len(l1.items) == 1 and len(l2.items) == 1


def test_an_external_generator_on_a_gpu_host_answers_sgen_with_bvh_and_nobody_else_can(site):
    """sgen/bvh/<id> (HANDOFF.md): a GPU-role host may put BVH text for sgen, which
    listens with its own key expression for every robot; a robot host may neither put
    one nor read them, and a stranger gets nothing."""
    from services.sgen.node import bvh_key

    sgen = site.host("gpu-pc", "sgen", robot="*")
    generator = site.host("gpu-pc", "generator", robot="*")
    robot = site.host("robot-pepper1", "motion")
    intruder = site.host("intruder", "x")
    got, robot_heard, intruder_heard = Collector(), Collector(), Collector()
    sgen.subscribe_raw(bvh_key("*"), got)
    robot.subscribe_raw(bvh_key("pepper1"), robot_heard)
    intruder.subscribe_raw(bvh_key("*"), intruder_heard)
    wait_matched(generator, bvh_key("pepper1", "pepper1-u0001"))
    robot.session.put(bvh_key("pepper1", "pepper1-u0002"), b"HIERARCHY from the robot host")
    intruder.session.put(bvh_key("pepper1", "pepper1-u0003"), b"HIERARCHY from a stranger")
    generator.session.put(bvh_key("pepper1", "pepper1-u0001"), b"HIERARCHY\nROOT Hips")
    generator.session.put(bvh_key("pepper2", "pepper2-u0001"), b"HIERARCHY\nROOT Hips")
    assert sorted(str(s.key_expr) for s in got.wait_for(2)) == [
        bvh_key("pepper1", "pepper1-u0001"),
        bvh_key("pepper2", "pepper2-u0001"),
    ]
    time.sleep(ABSENCE_S)
    assert len(got.items) == 2
    # each hears only its own put, delivered inside its own session
    assert [str(s.key_expr) for s in robot_heard.items] == [bvh_key("pepper1", "pepper1-u0002")]
    assert [str(s.key_expr) for s in intruder_heard.items] == [bvh_key("pepper1", "pepper1-u0003")]
    rules = {r["id"]: r for r in acl_json({"gpu-pc": AclHost(role="gpu")})["rules"]}
    assert "medgest/*/sgen/bvh/**" in rules["gpu-pc/pub-in"]["key_exprs"]
    assert keys.SGEN_BVH not in ROLES["robot"].publish + ROLES["robot"].subscribe + ROLES["monitor"].subscribe


def test_malformed_payloads_from_a_credentialed_peer_are_rejected_and_counted(site):
    robot = site.host("robot-pepper1", "motion")
    gpu = site.host("gpu-pc", "sgen", robot="*")
    trajs = Collector()
    robot.subscribe(keys.SGEN_TRAJECTORY, Trajectory, trajs)
    k = keys.key("pepper1", keys.SGEN_TRAJECTORY)
    wait_matched(gpu, k)
    bad_shape = encode(h.trajectory("u1", "sgen")).replace(b"\x02\x0c", b"\x02\x0b", 1)
    nan = h.trajectory("u2", "sgen").model_copy(update={"angles": __import__("numpy").full((2, 12), float("nan"))})
    for payload in (b"\x00not msgpack", encode(h.label("u0")), bad_shape, encode(nan)):
        gpu.publish_raw(k, payload)
    gpu.publish(keys.SGEN_TRAJECTORY, h.trajectory("ok", "sgen"))
    assert [t.utterance_id for t in trajs.wait_for(1)] == ["ok"]
    assert robot.counters["rejected.sgen/trajectory"] == 4


def test_a_tls_peer_without_listen_endpoints_opens(site):
    """zenoh's default peer listener is plain TCP; under TLS the bus must not ask for it."""
    t = TransportConfig(mode="peer", connect=[site.endpoint], tls=tls_for(site.certs, "gpu-pc"))
    with Bus(t, "x") as bus:
        assert list(bus.session.info.routers_zid())


def test_settings_errors_are_one_line():
    with pytest.raises(ValidationError, match="does not exist"):
        TransportConfig.model_validate({"tls": {"ca": "/nonexistent/ca.crt", "cert": "/x", "key": "/y"}})
    with pytest.raises(ValidationError, match="unknown role"):
        AclHost(role="admin")


def test_tls_config_refuses_plain_endpoints_and_acl_needs_tls(certs):
    tls = tls_for(certs, "robot-pepper1")
    with pytest.raises(ValidationError, match="must be tls/"):
        TransportConfig(mode="client", connect=["tcp/10.0.0.5:7447"], tls=tls)
    # loopback stays plain: a host's own processes reach its router that way
    local = TransportConfig(mode="router", listen=["tcp/127.0.0.1:7447"], connect=["tls/10.0.0.5:7447"], tls=tls)
    link = json.loads(str(zenoh_config(local)))["transport"]["link"]
    assert link["protocols"] == ["tls", "tcp"]
    with pytest.raises(ValidationError, match="acl needs tls"):
        TransportConfig(mode="router", acl={"x": AclHost(role="gpu")})
    conf = json.loads(str(zenoh_config(TransportConfig(mode="client", connect=["tls/127.0.0.1:1"], tls=tls))))
    assert conf["transport"]["link"]["protocols"] == ["tls"]
    assert conf["transport"]["link"]["tls"]["enable_mtls"] is True


def test_acl_json_is_default_deny_and_follows_the_roles():
    acl = acl_json({"robot-pepper1": AclHost(role="robot", robots=["pepper1"]), "gpu-pc": AclHost(role="gpu")})
    assert acl["default_permission"] == "deny"
    rules = {r["id"]: r for r in acl["rules"]}
    gpu_pub = rules["gpu-pc/pub-in"]["key_exprs"]
    assert "medgest/*/gsd/label" in gpu_pub and not any("motion/command" in k for k in gpu_pub)
    gpu_sub = rules["gpu-pc/sub-out"]["key_exprs"]
    assert not any(s in k for k in gpu_sub for s in (keys.AUDIO, keys.CAMERA))
    assert all(k.startswith("medgest/pepper1/") for k in rules["robot-pepper1/pub-in"]["key_exprs"])
    assert keys.MOTION_COMMAND not in ROLES["gpu"].publish
