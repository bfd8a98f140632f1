"""The whole pipeline across hosts: asr, mimic and the arbiter on the robot host,
gsd and sgen on the GPU PC, each host with its own router and the site router with
TLS and access control between them, all started by deploy/run-service.sh in their
own network namespaces. The classifier is killed mid-consultation and restarted:
every utterance still gets its label, in order, and ends executed. Then the GPU PC,
credentialed but buggy, sends malformed trajectories: the arbiter rejects and counts
them, and nothing moves."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from common import keys
from common.codec import encode
from common.paths import shared_data
from tests.deploy import helpers as h
from tests.deploy.harness import REPO, SecureLan
from tests.deploy.netns import Lan, unavailable

_why = unavailable()
_missing = [s for s in ("asr", "gsd", "mimic", "sgen", "motion") if not (REPO / "services" / s / "node.py").is_file()]
VIDEO = shared_data("video", "raise_arm_thumbs_up.mp4")
pytestmark = [
    pytest.mark.netns,
    pytest.mark.slow,
    pytest.mark.skipif(_why is not None, reason=f"no network namespaces: {_why}"),
    pytest.mark.skipif(bool(_missing), reason=f"services not written yet: {_missing}"),
    pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="espeak-ng is not installed"),
    pytest.mark.skipif(not VIDEO.is_file(), reason=f"{VIDEO} is missing"),
]
ACL = {"robot-pepper1": {"role": "robot", "robots": ["pepper1"]}, "gpu-pc": {"role": "gpu", "robots": ["*"]}}
#: our own sentences (speaking them is the microphone); what a human would label them
SCRIPT = [
    ("Would you mind if I press gently on your stomach?", "CONSENT"),
    ("Now breathe out slowly through your mouth.", "INSTRUCTION"),
    ("Your results came back from the lab yesterday.", "NEITHER"),
    ("Please turn your head to the left for me.", "INSTRUCTION"),
    ("We will see each other again in two weeks.", "NEITHER"),
]


@pytest.fixture(scope="module")
def hosts(certs: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[SecureLan, Path]]:
    work = tmp_path_factory.mktemp("pipeline")
    with Lan() as lan:
        lan.add_host("robot")
        lan.add_host("gpu")
        s = SecureLan(lan, certs, work, ACL, lease_ms=2000)
        s.start_router()
        s.start_host("robot", "robot-pepper1")
        s.start_host("gpu", "gpu-pc", robot="*")
        yield s, work
        s.stop_agents()


def _service(net: SecureLan, host: str, name: str, logs: Path, *extra: str) -> subprocess.Popen:
    return net.service(host, name, logs, *extra)


def test_pipeline_across_hosts_survives_the_classifier_being_killed(hosts):
    net, work = hosts
    from apps.demo.consultation import Line, build_track

    lines = [Line(ref=f"test:{i}", text=t, expected=e) for i, (t, e) in enumerate(SCRIPT)]
    lines = build_track(lines, work / "consultation.wav")
    logs = work / "logs"
    logs.mkdir()
    watch = net.agent("robot")
    for stream in (keys.UTTERANCE, keys.LABEL, keys.MOTION_OUTCOME, keys.MOTION_SENT, keys.MOTION_STATE):
        watch.send("sub", stream=stream)
    motion_rec = work / "motion.jsonl"
    procs = {
        "motion": _service(
            net,
            "robot",
            "motion",
            logs,
            "--set",
            "backend=record",
            "--set",
            "auto_activate=true",
            "--set",
            f"record_path={motion_rec}",
        ),
        "mimic": _service(net, "robot", "mimic", logs),
        "asr": _service(net, "robot", "asr", logs),
        "gsd": _service(net, "gpu", "gsd", logs, "--set", "all_robots=true"),
        "sgen": _service(net, "gpu", "sgen", logs),
    }

    def alive() -> set[str]:
        ev = watch.ask("alive", "alive", timeout=10)
        return {svc for services in (ev or {}).get("robots", {}).values() for svc in services}

    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and not {"asr", "gsd", "mimic", "sgen", "motion"} <= alive():
        assert all(p.poll() is None for p in procs.values()), f"a service died; logs in {logs}"
    assert {"asr", "gsd", "mimic", "sgen", "motion"} <= alive(), f"not all up; logs in {logs}"

    start_at = f"{time.time() + 1.5:.3f}"
    flags = ["--mode", "client", "--connect", "tcp/127.0.0.1:7447", "--robot", "pepper1"]
    camera = net.lan.popen(
        "robot",
        [
            str(REPO / ".venv/bin/python"),
            "-m",
            "apps",
            "bridge",
            "camera",
            str(VIDEO),
            "--loop",
            "--start-at",
            start_at,
            "--width",
            "640",
            *flags,
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        cwd=REPO,
    )
    audio = net.lan.popen(
        "robot",
        [
            str(REPO / ".venv/bin/python"),
            "-m",
            "apps",
            "bridge",
            "audio",
            str(work / "consultation.wav"),
            "--start-at",
            start_at,
            *flags,
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        cwd=REPO,
    )
    # the classifier dies as soon as the first sentence is labelled, and comes back
    assert watch.wait(lambda evs: watch.received(keys.LABEL), 120), f"no label; logs in {logs}"
    os.killpg(procs["gsd"].pid, signal.SIGKILL)
    procs["gsd"].wait(10)
    t_kill = time.monotonic()
    killed_after = len(set(watch.received(keys.LABEL)))
    # it stays down until the clinician has said another sentence
    assert watch.wait(lambda evs: [e for e in evs if e.get("stream") == keys.UTTERANCE and e["_t"] > t_kill], 60)
    procs["gsd"] = _service(net, "gpu", "gsd", logs, "--set", "all_robots=true")
    assert audio.wait(120) == 0

    def settled(evs) -> bool:
        utts, outs = set(watch.received(keys.UTTERANCE)), set(watch.received(keys.MOTION_OUTCOME))
        return len(utts) >= len(SCRIPT) and utts <= outs

    assert watch.wait(settled, 150), (watch.received(keys.UTTERANCE), watch.received(keys.MOTION_OUTCOME), logs)
    net.lan.stop(camera)
    utts = [e for e in watch.events if e.get("stream") == keys.UTTERANCE and e["ev"] == "recv"]
    labels = [e for e in watch.events if e.get("stream") == keys.LABEL and e["ev"] == "recv"]
    outcomes = {e["id"]: e for e in watch.events if e.get("stream") == keys.MOTION_OUTCOME and e["ev"] == "recv"}
    order = [u["id"] for u in sorted(utts, key=lambda u: u["seq"])]
    first_label = list(dict.fromkeys(e["id"] for e in labels))
    t_back = next(e["_t"] for e in labels if e["_t"] > t_kill)
    said_while_down = [u["id"] for u in utts if t_kill < u["_t"] < t_back]
    assert said_while_down, "the classifier must be down while sentences are said"
    print(
        {
            "utterances": order,
            "labelled_before_kill": killed_after,
            "said_while_down": said_while_down,
            "labels": {e["id"]: e["label"] for e in labels},
            "outcomes": {u: (outcomes[u]["status"], outcomes[u]["source"]) for u in order},
        }
    )
    assert first_label == order  # every utterance labelled, in the order it was said
    assert all(outcomes[u]["status"] == "executed" for u in order), outcomes
    assert {outcomes[u]["source"] for u in order} & {"mimic", "sgen"}
    assert all(e["backend"] for e in labels)

    # a credentialed but buggy GPU PC: malformed trajectories reach the arbiter, which
    # rejects and counts each; a mimic trajectory is not its to send (dropped by the router)
    def motion_rejected() -> int:
        states = [e for e in watch.events if e.get("stream") == keys.MOTION_STATE and e["ev"] == "recv"]
        return states[-1]["rejected"] if states else -1

    base, n_sent = motion_rejected(), len(watch.received(keys.MOTION_SENT))
    buggy = net.agent("gpu")
    nan = encode(h.trajectory("pepper1-u0900", "sgen")).replace(b"\x00" * 8, b"\x00\x00\x00\x00\x00\x00\xf8\x7f", 1)
    for payload in (b"\x93not a trajectory", encode(h.label("pepper1-u0900")), nan):
        buggy.send("raw", stream=keys.SGEN_TRAJECTORY, hex=payload.hex())
    buggy.send("pub", stream=keys.MIMIC_TRAJECTORY, i=901)
    assert watch.wait(lambda evs: motion_rejected() >= base + 3, 20), (base, motion_rejected())
    assert len(watch.received(keys.MOTION_SENT)) == n_sent  # nothing moved
    assert motion_rejected() == base + 3
    for p in procs.values():
        net.lan.stop(p)
