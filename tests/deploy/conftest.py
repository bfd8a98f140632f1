"""Fixtures for the deploy tests: certificates made by deploy/make-certs.sh, and a
TLS router with access control on loopback, with one client Bus per host."""

from __future__ import annotations

import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

from common.bus import Bus, TransportConfig
from common.secure import AclHost, TlsFiles
from tests.conftest import free_port

REPO = Path(__file__).resolve().parents[2]
MAKE_CERTS = REPO / "deploy" / "make-certs.sh"

#: the site used by the tests: names as in deploy/hosts/, plus a credentialed stranger
SITE_ACL = {
    "robot-pepper1": AclHost(role="robot", robots=["pepper1"]),
    "robot-pepper2": AclHost(role="robot", robots=["pepper2"]),
    "gpu-pc": AclHost(role="gpu"),
    "monitor-1": AclHost(role="monitor"),
}


def make_certs(out: Path, *hosts: str, ca_cn: str = "medgest site CA") -> Path:
    subprocess.run(
        [str(MAKE_CERTS), "-o", str(out), "--ca-cn", ca_cn, *hosts], check=True, capture_output=True, text=True
    )
    return out


@pytest.fixture(scope="session")
def certs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Site CA + router (127.0.0.1 and the netns addresses), two robot hosts, gpu-pc, monitor-1, intruder."""
    return make_certs(
        tmp_path_factory.mktemp("certs"),
        "router:127.0.0.1,10.77.1.1,10.77.2.1,10.77.3.1",
        "robot-pepper1",
        "robot-pepper2",
        "gpu-pc",
        "monitor-1",
        "intruder",
    )


@pytest.fixture(scope="session")
def rogue_certs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Another CA, with certificates that copy the site's names."""
    return make_certs(tmp_path_factory.mktemp("rogue"), "router:127.0.0.1", "robot-pepper1", ca_cn="rogue CA")


def tls_for(certs: Path, name: str, ca: Path | None = None) -> TlsFiles:
    return TlsFiles(ca=ca or certs / "ca.crt", cert=certs / f"{name}.crt", key=certs / f"{name}.key")


class Site:
    """A TLS router with the site's ACL on 127.0.0.1 and a factory of host Buses."""

    def __init__(self, certs: Path, endpoint: str, router: Bus):
        self.certs, self.endpoint, self.router = certs, endpoint, router
        self._buses: list[Bus] = []

    def host(self, name: str, service: str = "test", robot: str = "pepper1", **kw) -> Bus:
        t = TransportConfig(mode="client", connect=[self.endpoint], tls=tls_for(self.certs, name), robot=robot, **kw)
        bus = Bus(t, service).__enter__()
        self._buses.append(bus)
        return bus

    def close(self) -> None:
        for b in reversed(self._buses):
            b.close()


@pytest.fixture
def site(certs: Path) -> Iterator[Site]:
    endpoint = f"tls/127.0.0.1:{free_port()}"
    t = TransportConfig(mode="router", listen=[endpoint], tls=tls_for(certs, "router"), acl=SITE_ACL)
    with Bus(t, "router") as router:
        s = Site(certs, endpoint, router)
        try:
            yield s
        finally:
            s.close()
