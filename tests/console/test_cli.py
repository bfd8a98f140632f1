"""``medgest console`` from the command line: one-line errors, a token off loopback."""

from __future__ import annotations

import os
import re
import socket
import subprocess
import sys
from pathlib import Path

import httpx
import pytest

from apps.cli import main
from tests.conftest import free_port

ROOT = Path(__file__).parents[2]


@pytest.mark.parametrize(
    "argv, says",
    [
        (["console", "--listen", "nowhere"], "HOST:PORT"),
        (["console", "--robot", "bad/id"], "robot id"),
        (["console", "--set", "token=short"], "at least 16"),
        (["console", "--replay", "/nonexistent.mcap"], "no such file"),
        (["console", "--set", "frobnicate=1"], "unknown setting"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, says, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and err.startswith("medgest console:") and len(err.splitlines()) == 1


def test_a_port_in_use_is_one_line(capsys, tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        assert (
            main(
                ["console", "--replay", str(ROOT / "tests/recordings/utterances.mcap"), "--listen", f"127.0.0.1:{port}"]
            )
            == 2
        )
    err = capsys.readouterr().err.strip()
    assert f"cannot listen on 127.0.0.1:{port}" in err and len(err.splitlines()) == 1


def test_off_loopback_a_token_is_made_printed_and_asked_for():
    port = free_port()
    env = {**os.environ, "MEDGEST_LOG": "WARNING"}
    cmd = [sys.executable, "-m", "apps.cli", "console", "--replay", "tests/recordings/utterances.mcap"]
    proc = subprocess.Popen([*cmd, "--listen", f"0.0.0.0:{port}"], cwd=ROOT, env=env, stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout is not None
        url_line = proc.stdout.readline()
        token_line = proc.stdout.readline()
        assert url_line.strip() == f"medgest console: http://0.0.0.0:{port}/"
        token = re.search(r": (\S+)$", token_line.strip()).group(1)
        assert len(token) >= 16
        base = f"http://127.0.0.1:{port}"
        assert httpx.get(f"{base}/api/state").status_code == 401
        assert httpx.get(f"{base}/?token=nope").status_code == 401
        with httpx.Client(base_url=base) as c:
            assert c.get(f"/?token={token}", follow_redirects=True).status_code == 200
            state = c.get("/api/state").json()
            assert state["mode"] == "replay" and state["security"]["rejected_logins"] == 1
    finally:
        proc.terminate()
        assert proc.wait(15) == 0


def test_live_console_joins_the_bus_and_stops_cleanly(endpoint):
    import threading
    import time

    from common import keys
    from common.bus import Bus, TransportConfig
    from tests.console.helpers import state

    port = free_port()
    with Bus(TransportConfig(listen=[endpoint]), "test") as bus:
        cmd = [sys.executable, "-m", "apps", "console", "--connect", endpoint, "--robot", "pepper1", "pepper2"]
        env = {**os.environ, "MEDGEST_LOG": "WARNING"}
        proc = subprocess.Popen(
            [*cmd, "--listen", f"127.0.0.1:{port}"], cwd=ROOT, env=env, stdout=subprocess.PIPE, text=True
        )
        try:
            assert proc.stdout is not None
            assert proc.stdout.readline().strip() == f"medgest console: http://127.0.0.1:{port}/"
            got = threading.Event()
            deadline = time.monotonic() + 20
            while not got.is_set() and time.monotonic() < deadline:
                bus.publish(keys.MOTION_STATE, state(estop=True))
                robots = httpx.get(f"http://127.0.0.1:{port}/api/state").json()["robots"]
                assert set(robots) == {"pepper1", "pepper2"}
                if robots["pepper1"].get("arbiter", {}).get("mode") == "e-stopped":
                    got.set()
                got.wait(0.2)
            assert got.is_set(), "the console never showed the published state"
        finally:
            proc.terminate()
            assert proc.wait(15) == 0


def test_a_host_files_console_table_sets_listen_token_and_robots(tmp_path):
    import argparse

    from apps.console.cli import _settings

    host = tmp_path / "host.toml"
    host.write_text('[console]\nlisten = "0.0.0.0:8443"\ntoken = "from-the-host-file-0123"\nrobots = ["pepper2"]\n')
    args = argparse.Namespace(settings=str(host), overrides=[], listen=None, robot=None)
    s = _settings(args)
    assert (s.listen, s.token, s.robots, s.needs_token) == (
        "0.0.0.0:8443",
        "from-the-host-file-0123",
        ["pepper2"],
        True,
    )
    flags = argparse.Namespace(settings=str(host), overrides=["max_rows=50"], listen="127.0.0.1:9", robot=["pepper3"])
    s = _settings(flags)
    assert (s.listen, s.robots, s.max_rows, s.token) == ("127.0.0.1:9", ["pepper3"], 50, "from-the-host-file-0123")
