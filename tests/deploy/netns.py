"""Separate hosts on one machine, for tests: Linux network namespaces joined by veths.

``Lan`` builds a star: one namespace for the router and one per host, each host
joined to the router namespace by its own veth pair on ``10.77.<k>.0/24`` (router side
``.1``, host side ``.2``), so a link can be cut and restored on its own. Names carry
a random tag, so parallel runs do not meet, and everything is removed on close
(removing a namespace removes its veths). Needs root and ``ip`` (iproute2);
``unavailable()`` says why not, for a test to skip with a clear reason.

    with Lan() as lan:
        robot = lan.add_host("robot")            # Host(ns=..., ip="10.77.1.2", gateway="10.77.1.1")
        p = lan.popen("robot", [sys.executable, "-m", "services.asr", ...])
        lan.cut("robot"); ...; lan.restore("robot")
"""

from __future__ import annotations

import logging
import os
import shutil
import signal
import subprocess
import uuid
from dataclasses import dataclass
from typing import Any

log = logging.getLogger(__name__)
SUBNET = "10.77"


class NetnsError(RuntimeError):
    """An ``ip`` command failed; the message has its stderr."""


def _ip(*args: str, ns: str | None = None) -> str:
    argv = ["ip", *(["-n", ns] if ns else []), *args]
    r = subprocess.run(argv, capture_output=True, text=True, timeout=20)
    if r.returncode != 0:
        raise NetnsError(f"{' '.join(argv)}: {r.stderr.strip() or r.returncode}")
    return r.stdout


def unavailable() -> str | None:
    """None if namespaces can be made here, else the reason they cannot."""
    if shutil.which("ip") is None:
        return "the ip command (iproute2) is not installed"
    if os.geteuid() != 0:
        return "network namespaces need root"
    name = f"mgprobe{uuid.uuid4().hex[:6]}"
    try:
        _ip("netns", "add", name)
    except (NetnsError, OSError, subprocess.TimeoutExpired) as exc:
        return f"ip netns add is not permitted here: {exc}"
    try:
        _ip("netns", "delete", name)
    except NetnsError:
        pass
    return None


@dataclass(frozen=True)
class Host:
    name: str
    ns: str
    ip: str  #: the host's address
    gateway: str  #: the router namespace's address on this host's link
    veth_router: str  #: the router-side end (cut here)
    veth_host: str


class Lan:
    """A router namespace and hosts around it; a context manager."""

    def __init__(self, tag: str | None = None, subnet: str = SUBNET):
        self.tag = tag or uuid.uuid4().hex[:5]
        self.subnet = subnet
        self.router_ns = f"mg{self.tag}-router"
        self.hosts: dict[str, Host] = {}
        self._procs: list[subprocess.Popen] = []
        self._made: list[str] = []

    def __enter__(self) -> Lan:
        _ip("netns", "add", self.router_ns)
        self._made.append(self.router_ns)
        _ip("link", "set", "lo", "up", ns=self.router_ns)
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def add_host(self, name: str) -> Host:
        k = len(self.hosts) + 1
        ns = f"mg{self.tag}-{name}"
        vr, vh = f"mg{self.tag}r{k}", f"mg{self.tag}h{k}"
        _ip("netns", "add", ns)
        self._made.append(ns)
        _ip("link", "set", "lo", "up", ns=ns)
        _ip("link", "add", vr, "netns", self.router_ns, "type", "veth", "peer", "name", vh, "netns", ns)
        gw, ip = f"{self.subnet}.{k}.1", f"{self.subnet}.{k}.2"
        _ip("addr", "add", f"{gw}/24", "dev", vr, ns=self.router_ns)
        _ip("addr", "add", f"{ip}/24", "dev", vh, ns=ns)
        _ip("link", "set", vr, "up", ns=self.router_ns)
        _ip("link", "set", vh, "up", ns=ns)
        host = Host(name, ns, ip, gw, vr, vh)
        self.hosts[name] = host
        return host

    def ns_of(self, name: str) -> str:
        return self.router_ns if name == "router" else self.hosts[name].ns

    def cut(self, name: str) -> None:
        """Take the host's link down (both ends): nothing passes until ``restore``."""
        h = self.hosts[name]
        _ip("link", "set", h.veth_router, "down", ns=self.router_ns)
        _ip("link", "set", h.veth_host, "down", ns=h.ns)

    def restore(self, name: str) -> None:
        h = self.hosts[name]
        _ip("link", "set", h.veth_router, "up", ns=self.router_ns)
        _ip("link", "set", h.veth_host, "up", ns=h.ns)

    def popen(self, name: str, argv: list[str], **kw: Any) -> subprocess.Popen:
        """Start ``argv`` inside the namespace of ``name`` ("router" or a host)."""
        kw.setdefault("start_new_session", True)
        p = subprocess.Popen(["ip", "netns", "exec", self.ns_of(name), *argv], **kw)
        self._procs.append(p)
        return p

    def run(self, name: str, argv: list[str], **kw: Any) -> subprocess.CompletedProcess:
        kw.setdefault("capture_output", True)
        kw.setdefault("text", True)
        kw.setdefault("timeout", 30)
        return subprocess.run(["ip", "netns", "exec", self.ns_of(name), *argv], **kw)

    def stop(self, p: subprocess.Popen, timeout: float = 5.0) -> int | None:
        if p.poll() is None:
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
            try:
                p.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout)
        return p.returncode

    def close(self) -> None:
        for p in reversed(self._procs):
            try:
                self.stop(p)
            except (ProcessLookupError, subprocess.TimeoutExpired, OSError):
                log.warning("process %d did not stop", p.pid)
        self._procs.clear()
        for ns in reversed(self._made):
            try:
                _ip("netns", "delete", ns)
            except NetnsError as exc:
                log.warning("cannot delete namespace %s: %s", ns, exc)
        self._made.clear()
