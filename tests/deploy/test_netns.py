"""Real separate hosts on one machine: a router, a robot host, a GPU PC and a rogue
host in their own network namespaces, joined by veth pairs that the tests create,
cut and remove. The router is started by deploy/run-service.sh with mutual TLS and
the site's access control."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from common import keys
from common.codec import encode
from tests.deploy import helpers as h
from tests.deploy.harness import PORT, SecureLan, deployed_link
from tests.deploy.netns import Lan, unavailable

_why = unavailable()
pytestmark = [pytest.mark.netns, pytest.mark.skipif(_why is not None, reason=f"no network namespaces: {_why}")]

ACL = {"robot-pepper1": {"role": "robot", "robots": ["pepper1"]}, "gpu-pc": {"role": "gpu", "robots": ["*"]}}
ROBOT_UTT = keys.key("pepper1", keys.UTTERANCE)


@pytest.fixture(scope="module")
def lan_site(certs: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[SecureLan]:
    with Lan() as lan:
        for name in ("robot", "gpu", "rogue"):
            lan.add_host(name)
        s = SecureLan(lan, certs, tmp_path_factory.mktemp("hosts"), ACL, lease_ms=deployed_link()["lease_ms"])
        s.start_router()
        s.start_host("robot", "robot-pepper1")
        s.start_host("gpu", "gpu-pc", robot="*")
        yield s


@pytest.fixture
def net(lan_site: SecureLan) -> Iterator[SecureLan]:
    """The shared LAN, with this test's agents stopped after it (their caches too)."""
    try:
        yield lan_site
    finally:
        lan_site.stop_agents()


def _pair(net: SecureLan):
    robot = net.agent("robot")
    gpu = net.agent("gpu")
    gpu.send("sub", stream=keys.UTTERANCE, robot="*")
    gpu.send("sub_plain", stream=keys.UTTERANCE, robot="*")
    matched = robot.ask("matched", "matched", stream=keys.UTTERANCE)
    assert matched is not None and matched["ok"]
    return robot, gpu


def _series_through_cut(net: SecureLan, cut_s: float, n: int, period: float) -> tuple[list, float, dict]:
    """Utterances from the robot host to the GPU PC while the robot host's link is
    down for ``cut_s``: (ids received in order, seconds from the link's return until
    everything sent before it had arrived, the GPU side's counters)."""
    robot, gpu = _pair(net)
    robot.send("series", stream=keys.UTTERANCE, n=n, period=period)
    assert robot.wait(lambda evs: sum(e["ev"] == "sent" for e in evs) >= 5, 10)
    net.lan.cut("robot")
    t_cut = time.monotonic()
    time.sleep(cut_s)  # the fault under test: the link stays down this long
    net.lan.restore("robot")
    t_back = time.monotonic()
    assert t_back - t_cut >= cut_s
    assert robot.wait_ev("series_done", n * period + 30)
    assert gpu.wait(lambda evs: len(gpu.received(keys.UTTERANCE)) >= n, 30), gpu.received(keys.UTTERANCE)
    before = {f"pepper1-u{e['i']:04d}" for e in robot.events if e["ev"] == "sent" and e["_t"] < t_back}
    arrived = {e["id"]: e["_t"] for e in gpu.events if e["ev"] == "recv"}
    backlog_s = max(arrived[i] for i in before) - t_back
    return gpu.received(keys.UTTERANCE), backlog_s, gpu.counters()


def test_three_second_cut_loses_no_utterance(net):
    got, backlog_s, counters = _series_through_cut(net, 3.0, n=40, period=0.1)
    assert got == [f"pepper1-u{i:04d}" for i in range(40)]
    assert counters.get("missed", 0) == 0 and counters.get("rejected", 0) == 0
    print(f"3 s cut: the backlog arrived {backlog_s:.2f} s after the link returned")


@pytest.mark.slow
def test_thirty_second_cut_recovers_every_utterance_within_two_seconds_of_the_return(net):
    """A sentence every 0.5 s, the robot host's link down 30 s: the session drops and
    comes back; what was said meanwhile (in the publisher's cache) arrives, in order,
    shortly after the link returns."""
    got, after, counters = _series_through_cut(net, 30.0, n=70, period=0.5)
    assert got[:70] == [f"pepper1-u{i:04d}" for i in range(70)]
    assert counters.get("missed", 0) == 0
    print(f"30 s cut: the backlog arrived {after:.2f} s after the link returned")
    assert after < 2.0


@pytest.mark.slow
def test_cut_past_the_lease_recovers_every_utterance_from_the_cache(net):
    """The session drops (the deployed lease, 0.5 s; cut 5 s) and reconnects; the advanced subscriber
    fetches what was published meanwhile from the publisher's cache, in order."""
    got, after, counters = _series_through_cut(net, 5.0, n=60, period=0.1)
    assert got[:60] == [f"pepper1-u{i:04d}" for i in range(60)]
    assert counters.get("missed", 0) == 0
    # the control: a plain subscriber on the same host lost what was sent in the cut
    plain = sum(e["ev"] == "recv_plain" for e in net.agents[1].events)
    assert plain < 60 - 10, f"the session did not drop (plain subscriber got {plain}/60)"
    print(f"5 s cut (lease {net.lease_ms} ms): the backlog arrived {after:.2f} s after the link returned")


@pytest.mark.slow
@pytest.mark.parametrize("sent_after_s", [0.0, 1.5])
def test_the_last_label_sent_into_a_cut_arrives_after_the_return(net, sent_after_s):
    """The GPU PC labels a sentence just as (0 s) or after (1.5 s, past the lease) the
    robot host's link goes down, and says nothing after it, so no newer label reveals
    the gap: the robot host still gets it from the publisher's cache once the link is
    back (common.qos: the publisher's heartbeat and its reappearance both tell the
    subscriber what it missed). The arbiter would otherwise wait for that label."""
    robot = net.agent("robot")
    gpu = net.agent("gpu")
    robot.send("sub", stream=keys.LABEL)
    assert gpu.ask("matched", "matched", stream=keys.LABEL)["ok"]
    gpu.send("pub", stream=keys.LABEL, i=1)
    assert robot.wait(lambda evs: robot.received(keys.LABEL), 10)
    net.lan.cut("robot")
    t_cut = time.monotonic()
    time.sleep(sent_after_s)
    gpu.send("pub", stream=keys.LABEL, i=2)
    time.sleep(max(0.0, 3.0 - (time.monotonic() - t_cut)))  # the link stays down 3 s in all
    net.lan.restore("robot")
    t_back = time.monotonic()
    got = robot.wait(lambda evs: next((e for e in evs if e["ev"] == "recv" and e["id"] == "pepper1-u0002"), None), 10)
    assert got, f"the label sent into the cut never arrived: {robot.received(keys.LABEL)}"
    print(f"label sent {sent_after_s} s into the cut arrived {got['_t'] - t_back:.2f} s after the return")
    assert got["_t"] - t_back < 3.0
    assert robot.received(keys.LABEL) == ["pepper1-u0001", "pepper1-u0002"]


def test_a_rogue_host_without_credentials_gets_nothing_and_sends_nothing(net, tmp_path):
    robot = net.agent("robot")
    gpu = net.agent("gpu")
    robot.send("sub", stream=keys.MOTION_COMMAND)
    gpu.send("sub", stream=keys.UTTERANCE, robot="*")
    gw = net.lan.hosts["rogue"].gateway
    # TLS with no client certificate (as peer and as client), and plain TCP
    cfg = tmp_path / "rogue.json5"
    cfg.write_text(
        '{ connect: { endpoints: ["tls/' + f"{gw}:{PORT}" + '"] }, transport: { link: { tls: '
        '{ root_ca_certificate: "' + str(net.certs / "ca.crt") + '" } } } }'
    )
    attempts = (
        ["--mode", "peer", "--zenoh-config", str(cfg)],
        ["--mode", "client", "--zenoh-config", str(cfg)],
        ["--mode", "client", "--connect", f"tcp/{gw}:{PORT}"],
    )
    rogues = []
    for flags in attempts:
        try:
            rogues.append(net.agent("rogue", config=_empty(tmp_path), flags=flags))
        except RuntimeError as exc:  # refused at open: fine, it has nothing
            assert "Unable to connect" in str(exc) or "cannot open" in str(exc), exc
    for rogue in rogues:  # those that opened a session have no link to anyone
        links = rogue.ask("links", "links")
        assert (links["routers"], links["peers"]) == (0, 0)
        rogue.send("sub", stream=keys.UTTERANCE, robot="*")
        rogue.send("pub", stream=keys.MOTION_COMMAND)
    assert robot.ask("matched", "matched", stream=keys.UTTERANCE)["ok"]
    robot.send("pub", stream=keys.UTTERANCE, i=1)
    assert gpu.wait(lambda evs: gpu.received(keys.UTTERANCE), 10)
    for rogue in rogues:
        assert rogue.received(keys.UTTERANCE) == []
    assert robot.received(keys.MOTION_COMMAND) == []


def _empty(folder: Path) -> Path:
    p = folder / "empty.toml"
    p.write_text("")
    return p


def test_a_credentialed_but_buggy_or_unauthorised_peer_moves_nothing(net):
    """gpu-pc has a valid certificate: its motion command and mimic trajectory are
    dropped by the router (not its role); its malformed sgen trajectories reach the
    robot host, which rejects and counts each, and only the valid one is accepted."""
    robot = net.agent("robot")
    gpu = net.agent("gpu")
    for stream in (keys.MOTION_COMMAND, keys.MIMIC_TRAJECTORY, keys.SGEN_TRAJECTORY, keys.LABEL):
        robot.send("sub", stream=stream)
    assert gpu.ask("matched", "matched", stream=keys.SGEN_TRAJECTORY)["ok"]
    gpu.send("pub", stream=keys.MOTION_COMMAND)
    gpu.send("pub", stream=keys.MIMIC_TRAJECTORY, i=1)
    nan = h.trajectory("pepper1-u0002", "sgen").model_copy(update={"angles": h.np_full((2, 12), float("nan"))})
    for payload in (b"\xc1garbage", encode(h.label("pepper1-u0002")), encode(nan)):
        gpu.send("raw", stream=keys.SGEN_TRAJECTORY, hex=payload.hex())
    gpu.send("pub", stream=keys.SGEN_TRAJECTORY, i=3)
    gpu.send("pub", stream=keys.LABEL, i=3)
    assert robot.wait(lambda evs: robot.received(keys.LABEL) and robot.received(keys.SGEN_TRAJECTORY), 10)
    counters = robot.counters()
    assert counters.get("rejected.sgen/trajectory") == 3
    assert robot.received(keys.SGEN_TRAJECTORY) == ["pepper1-u0003"]
    assert robot.received(keys.MOTION_COMMAND) == [] and robot.received(keys.MIMIC_TRAJECTORY) == []


@pytest.mark.slow
def test_the_robot_host_sees_the_gpu_pc_go_within_a_lease_of_a_cut(net):
    """With the deployed lease on the link (0.5 s), the GPU PC's services vanish from
    the robot host's view within about a lease of the cut, and are back soon after the return:
    the signal the arbiter can take to the safe pose and back (common.presence)."""
    robot = net.agent("robot")
    gpu = net.agent("gpu", flags=["--name", "gsd"])
    robot.send("presence", services=["gsd"])
    gpu.send("announce")
    assert robot.wait(lambda evs: [e for e in evs if e["ev"] == "presence" and e["up"]], 10)
    net.lan.cut("robot")
    t_cut = time.monotonic()
    lost = robot.wait(lambda evs: next((e for e in evs if e["ev"] == "presence" and not e["up"]), None), 10)
    assert lost, "the robot host never noticed the cut"
    time.sleep(max(0.0, 3.0 - (time.monotonic() - t_cut)))  # the link stays down 3 s in all
    net.lan.restore("robot")
    t_back = time.monotonic()
    back = robot.wait(
        lambda evs: next((e for e in evs if e["ev"] == "presence" and e["up"] and e["_t"] > t_back), None), 10
    )
    assert back, "the GPU PC's services did not come back"
    print(
        f"gsd lost {lost['_t'] - t_cut:.2f} s after the cut, back {back['_t'] - t_back:.2f} s after the return "
        f"(lease {net.lease_ms} ms)"
    )
    assert lost["_t"] - t_cut < 1.5 * net.lease_ms / 1000 + 0.3


@pytest.mark.slow
def test_a_host_announces_only_the_services_of_its_role(net):
    """The GPU PC posing as the robot's arbiter (a liveliness token for motion) is
    dropped by the site router; its own gsd reaches the robot host (common.secure)."""
    robot = net.agent("robot")
    robot.send("presence", services=["gsd", "motion"])
    fake = net.agent("gpu", flags=["--name", "motion"])
    real = net.agent("gpu", flags=["--name", "gsd"])
    fake.send("announce")
    assert fake.wait_ev("announced")
    real.send("announce")
    assert robot.wait(lambda evs: [e for e in evs if e["ev"] == "presence" and e["service"] == "gsd" and e["up"]], 10)
    time.sleep(0.5)  # the forged token went first on the same link: it would be here by now
    assert not robot.wait(lambda evs: [e for e in evs if e["ev"] == "presence" and e["service"] == "motion"], 0.1)
