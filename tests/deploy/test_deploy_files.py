"""The files of deploy/: host configs, certificates, launch script, systemd units."""

from __future__ import annotations

import argparse
import importlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from common.bus import transport_from_args
from common.secure import ROLES
from common.settings import load_settings, read_host_file
from tests.deploy.conftest import MAKE_CERTS, REPO, make_certs

HOSTS = REPO / "deploy" / "hosts"
SERVICES = ("asr", "gsd", "mimic", "sgen", "motion")


@pytest.fixture(scope="module")
def site_copy(tmp_path_factory) -> Path:
    """deploy/hosts/ next to a certs/ folder made for its names, as on a site."""
    root = tmp_path_factory.mktemp("site")
    shutil.copytree(HOSTS, root / "hosts")
    make_certs(root / "certs", "router:127.0.0.1,router.local", "robot-pepper1", "gpu-pc")
    return root


@pytest.mark.parametrize("name", ["robot", "gpu", "router"])
def test_host_files_validate(site_copy, name):
    path = site_copy / "hosts" / f"{name}.toml"
    data = read_host_file(path)
    ns = argparse.Namespace(settings=str(path))
    router = transport_from_args(ns, data["router"])
    assert router.mode == "router" and router.tls is not None and router.tls.ca.is_file()
    if name == "router":
        assert {cn: h.role for cn, h in router.acl.items()} == {"robot-pepper1": "robot", "gpu-pc": "gpu"}
        assert all(e.startswith("tls/") for e in router.listen)
        return
    services = transport_from_args(ns, data["transport"])
    assert services.mode == "client" and services.connect == ["tcp/127.0.0.1:7447"]
    assert router.listen == services.connect and router.connect[0].startswith("tls/")
    for svc in SERVICES:
        if svc in data:  # every service table is valid for that service's settings
            model = importlib.import_module(f"services.{svc}.config").Settings
            load_settings(model, svc, path, env={})


def test_every_host_announces_the_same_short_lease():
    """Each side of a link declares it dead after the other side's lease, so the
    robot host notices a cut after the site router's: all the same, short enough to
    start the safe move within 1 s of a cut (tests/deploy/test_cut.py measures it)."""
    leases = {name: read_host_file(HOSTS / f"{name}.toml")["router"]["lease_ms"] for name in ("robot", "gpu", "router")}
    assert len(set(leases.values())) == 1 and leases["router"] <= 600, leases


def test_the_robot_host_runs_the_robot_side_and_the_gpu_pc_the_rest():
    robot, gpu = read_host_file(HOSTS / "robot.toml"), read_host_file(HOSTS / "gpu.toml")
    assert {"asr", "mimic", "motion"} <= set(robot) and not {"gsd", "sgen"} & set(robot)
    assert {"gsd", "sgen"} <= set(gpu) and gpu["transport"]["robot"] == "*"
    assert robot["motion"]["auto_activate"] is False  # nothing moves before an operator's activate


def test_secure_cli_prints_the_router_acl_and_config(site_copy):
    py = [sys.executable, "-m", "apps", "secure"]
    r = subprocess.run([*py, "acl", str(site_copy / "hosts" / "router.toml")], capture_output=True, text=True, cwd=REPO)
    acl = json.loads(r.stdout)
    assert acl["default_permission"] == "deny" and {s["id"] for s in acl["subjects"]} == {"robot-pepper1", "gpu-pc"}
    r = subprocess.run(
        [*py, "zenoh-config", str(site_copy / "hosts" / "robot.toml")], capture_output=True, text=True, cwd=REPO
    )
    conf = json.loads(r.stdout)
    assert conf["mode"] == "router" and conf["transport"]["link"]["tls"]["enable_mtls"] is True
    r = subprocess.run([*py, "acl", str(HOSTS / "nope.toml")], capture_output=True, text=True, cwd=REPO)
    assert r.returncode != 0 and "does not exist" in r.stderr and "Traceback" not in r.stderr
    r = subprocess.run([*py, "roles"], capture_output=True, text=True, cwd=REPO)
    assert all(role in r.stdout for role in ROLES)


def test_make_certs_makes_a_ca_and_verifiable_host_certificates(tmp_path):
    out = make_certs(tmp_path, "router:10.77.1.1,router.local", "gpu-pc")
    for name in ("router", "gpu-pc"):
        v = subprocess.run(
            ["openssl", "verify", "-CAfile", str(out / "ca.crt"), str(out / f"{name}.crt")],
            capture_output=True,
            text=True,
        )
        assert v.returncode == 0, v.stderr
        assert oct(os.stat(out / f"{name}.key").st_mode & 0o777) == "0o600"
    text = subprocess.run(
        ["openssl", "x509", "-in", str(out / "router.crt"), "-noout", "-text"], capture_output=True, text=True
    ).stdout
    assert "CN = router" in text and "IP Address:10.77.1.1" in text and "DNS:router.local" in text
    ca = (out / "ca.crt").read_bytes()
    make_certs(tmp_path, "robot-pepper2")  # a later host joins the same CA
    assert (out / "ca.crt").read_bytes() == ca
    bad = subprocess.run([str(MAKE_CERTS), "-o", str(tmp_path), "bad name!"], capture_output=True, text=True)
    assert bad.returncode == 2 and "host name" in bad.stderr


@pytest.mark.parametrize(
    "argv,message",
    [
        (["foo", "--host-config", str(HOSTS / "robot.toml")], "unknown service"),
        (["asr"], "--host-config FILE is required"),
        (["asr", "--host-config", "/nonexistent.toml"], "does not exist"),
    ],
)
def test_run_service_refuses_bad_arguments_in_one_line(argv, message):
    r = subprocess.run([str(REPO / "deploy" / "run-service.sh"), *argv], capture_output=True, text=True)
    assert r.returncode == 2 and message in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_a_router_without_its_certificates_says_so_in_one_line(tmp_path):
    shutil.copytree(HOSTS, tmp_path / "hosts")  # no certs/ beside it
    r = subprocess.run(
        [str(REPO / "deploy" / "run-service.sh"), "router", "--host-config", str(tmp_path / "hosts" / "router.toml")],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and "ca.crt does not exist" in r.stderr and "make-certs" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_systemd_units_render_for_a_host(tmp_path):
    r = subprocess.run(
        [
            str(REPO / "deploy" / "systemd" / "install.sh"),
            "--host-config",
            str(HOSTS / "gpu.toml"),
            "--dest",
            str(tmp_path),
            "--no-enable",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert "gsd sgen" in r.stdout
    unit = (tmp_path / "medgest@.service").read_text()
    assert not [p for p in ("@MEDGEST_HOME@", "@HOST_CONFIG@", "@USER@") if p in unit]
    assert f"ExecStart={REPO}/deploy/run-service.sh %i --host-config {HOSTS / 'gpu.toml'}" in unit
    if shutil.which("systemd-analyze"):
        (tmp_path / "medgest@gsd.service").symlink_to("medgest@.service")
        v = subprocess.run(
            [
                "systemd-analyze",
                "verify",
                "--man=no",
                str(tmp_path / "medgest-router.service"),
                str(tmp_path / "medgest@gsd.service"),
            ],
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert v.returncode == 0, v.stderr


def test_netns_says_why_it_cannot_run(monkeypatch):
    from tests.deploy import netns

    monkeypatch.setattr(netns.os, "geteuid", lambda: 1000)
    assert netns.unavailable() == "network namespaces need root"
    monkeypatch.setattr(netns.shutil, "which", lambda _name: None)
    assert "iproute2" in netns.unavailable()
