"""The bus tools on a secured site: ``medgest router``, ``status`` and ``record`` read a
host file (``--settings``) like every service, and ``record`` records, with no key
given, every stream that the host's role may read through the site router's ACL."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from apps.tools import record_keys
from common import keys
from common.bus import Bus, TransportConfig
from common.messages import Label, Utterance
from common.recording import read
from tests.conftest import Collector, free_port, wait_matched
from tests.deploy import helpers as h
from tests.deploy.conftest import REPO, SITE_ACL, tls_for
from tests.deploy.harness import host_file

PY = [sys.executable, "-m", "apps"]
GRACE_S = 0.5  # after a control subscriber on the same path got a sample, for the recorder to write it


def _tls(certs: Path, name: str) -> dict[str, str]:
    return {k: str(v) for k, v in tls_for(certs, name).model_dump().items() if k != "verify_name"}


def _client_file(folder: Path, certs: Path, name: str, endpoint: str, robot: str) -> Path:
    return host_file(
        folder, name, {"transport": {"mode": "client", "connect": [endpoint], "robot": robot, "tls": _tls(certs, name)}}
    )


def _wait_port(port: int, proc: subprocess.Popen, timeout: float = 20.0) -> None:
    assert proc.stderr is not None
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            socket.create_connection(("127.0.0.1", port), 0.2).close()
            return
        except OSError:
            time.sleep(0.05)
    raise AssertionError(f"router did not listen on {port}: {proc.stderr.read() if proc.poll() is not None else ''}")


def test_the_router_runs_from_its_host_file_with_tls_and_acl(certs, tmp_path):
    """``medgest router --settings FILE`` takes the [router] table (TLS listener, ACL,
    lease); ``medgest status --settings FILE`` joins through it as a host's services do."""
    port = free_port()
    acl = {cn: a.model_dump() for cn, a in SITE_ACL.items()}
    cfg = host_file(
        tmp_path,
        "router",
        {"router": {"listen": [f"tls/127.0.0.1:{port}"], "lease_ms": 800, "tls": _tls(certs, "router"), "acl": acl}},
    )
    router = subprocess.Popen(
        [*PY, "router", "--settings", str(cfg)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=REPO
    )
    try:
        _wait_port(port, router)
        endpoint = f"tls/127.0.0.1:{port}"
        with Bus(
            TransportConfig(mode="client", connect=[endpoint], tls=tls_for(certs, "gpu-pc"), robot="*"), "gsd"
        ) as gpu:
            gpu.announce()
            robot_file = _client_file(tmp_path, certs, "robot-pepper1", endpoint, "pepper1")
            r = subprocess.run(
                [*PY, "status", "--settings", str(robot_file), "--json", "--timeout", "3"],
                capture_output=True,
                text=True,
                timeout=60,
                cwd=REPO,
            )
            assert r.returncode == 0, r.stderr
            assert "gsd" in json.loads(r.stdout)["robots"]["all"]
            # the same file without its certificate: the TLS listener refuses the link
            bare = host_file(tmp_path, "bare", {"transport": {"mode": "client", "connect": [endpoint]}})
            r = subprocess.run(
                [*PY, "status", "--settings", str(bare), "--json", "--timeout", "1"],
                capture_output=True,
                text=True,
                timeout=60,
                cwd=REPO,
            )
            assert "gsd" not in r.stdout
    finally:
        router.send_signal(signal.SIGTERM)
        router.wait(10)
    assert router.returncode == 0


@pytest.mark.parametrize(
    "tables,message",
    [
        ({"transport": {"mode": "client"}}, "has no [router] table"),
        ({"router": {"lease_ms": 10}}, "router settings: lease_ms"),
        ({"router": {"tls": {"ca": "/nonexistent/ca.crt", "cert": "/x", "key": "/y"}}}, "does not exist"),
    ],
)
def test_the_router_refuses_a_bad_host_file_in_one_line(tmp_path, tables, message):
    cfg = host_file(tmp_path, "bad", tables)
    r = subprocess.run([*PY, "router", "--settings", str(cfg)], capture_output=True, text=True, timeout=60, cwd=REPO)
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr


def test_every_tool_takes_the_same_transport_flags_and_settings():
    from apps.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command").choices
    for tool in ("status", "record", "replay", "router"):
        flags = {o for a in sub[tool]._actions for o in a.option_strings}
        assert {"--settings", "--mode", "--connect", "--listen", "--robot", "--tls-cert"} <= flags, tool


def test_record_keys_name_each_stream_of_the_robot():
    ks = record_keys("pepper1")
    assert keys.key("pepper1", keys.LABEL) in ks and f"{keys.key('pepper1', keys.SGEN_BVH)}/*" in ks
    assert all(k.startswith("medgest/pepper1/") for k in ks) and "medgest/**" not in ks
    assert keys.key("*", keys.UTTERANCE) in record_keys("*")


def _record(file: Path, out: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [*PY, "record", "--settings", str(file), "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO,
    )


def _stop(rec: subprocess.Popen) -> None:
    assert rec.stderr is not None
    rec.send_signal(signal.SIGINT)
    assert rec.wait(20) == 0, rec.stderr.read()


def test_record_on_a_secured_site_records_what_the_host_may_read_with_no_key_given(site, tmp_path):
    """A robot host's recorder gets its robot's sentences and audio and the GPU PC's
    labels; the GPU PC's recorder (robot "*") gets every robot's sentences and labels
    but, as its role says, no audio."""
    robot1, robot2 = site.host("robot-pepper1", "asr"), site.host("robot-pepper2", "asr", robot="pepper2")
    gpu = site.host("gpu-pc", "gsd", robot="*")

    # the robot host pepper1
    out1 = tmp_path / "robot.mcap"
    rec = _record(_client_file(tmp_path, site.certs, "robot-pepper1", site.endpoint, "pepper1"), out1)
    try:
        for bus, stream in ((gpu, keys.LABEL), (robot1, keys.UTTERANCE), (robot1, keys.AUDIO)):
            wait_matched(bus, keys.key("pepper1", stream), timeout=30)  # the recorder is the only subscriber
        control = Collector()
        site.host("robot-pepper1", "control").subscribe(keys.LABEL, Label, control)
        robot1.publish(keys.UTTERANCE, h.utterance(1))
        robot1.publish(keys.AUDIO, h.audio(1))
        gpu.publish(keys.LABEL, h.label("pepper1-u0001"))
        assert control.wait_for(1)
        time.sleep(GRACE_S)
    finally:
        _stop(rec)
    got = {m.key for m in read(out1)}
    assert {keys.key("pepper1", s) for s in (keys.UTTERANCE, keys.AUDIO, keys.LABEL)} <= got, got

    # the GPU PC, for every robot
    out2 = tmp_path / "gpu.mcap"
    rec = _record(_client_file(tmp_path, site.certs, "gpu-pc", site.endpoint, "*"), out2)
    try:
        wait_matched(robot2, keys.key("pepper2", keys.UTTERANCE), timeout=30)
        wait_matched(gpu, keys.key("pepper2", keys.LABEL), timeout=30)
        control = Collector()
        site.host("gpu-pc", "control", robot="*").subscribe(keys.LABEL, Label, control, robot="pepper2")
        heard = Collector()
        site.host("gpu-pc", "control", robot="*").subscribe(keys.UTTERANCE, Utterance, heard, robot="pepper2")
        robot2.publish(keys.AUDIO, h.audio(2, robot="pepper2"))
        robot2.publish(keys.UTTERANCE, h.utterance(2, robot="pepper2"))
        gpu.publish(keys.LABEL, h.label("pepper2-u0002", robot="pepper2"))
        assert control.wait_for(1) and heard.wait_for(1)
        time.sleep(GRACE_S)
    finally:
        _stop(rec)
    got = {m.key for m in read(out2)}
    assert {keys.key("pepper2", keys.UTTERANCE), keys.key("pepper2", keys.LABEL)} <= got, got
    assert not [k for k in got if keys.AUDIO in k or keys.CAMERA in k], got
    assert os.path.getsize(out2) > 0
