"""The page over https with client certificates from a site CA (mutual TLS)."""

from __future__ import annotations

import ssl
import subprocess
from pathlib import Path

import httpx
import pytest

from apps.console.app import ConsoleServer
from apps.console.auth import Auth
from apps.console.model import ConsoleState
from apps.console.settings import ConsoleSettings


def _openssl(*args: str, cwd: Path) -> None:
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True)


@pytest.fixture(scope="module")
def pki(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("pki")
    _openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", "ca.key", "-out", "ca.crt",
             "-days", "2", "-subj", "/CN=test-ca", cwd=d)  # fmt: skip
    (d / "san.ext").write_text("subjectAltName=IP:127.0.0.1\n")
    for name in ("server", "client"):
        _openssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", f"{name}.key", "-out", f"{name}.csr",
                 "-subj", f"/CN={name}", cwd=d)  # fmt: skip
        _openssl("x509", "-req", "-in", f"{name}.csr", "-CA", "ca.crt", "-CAkey", "ca.key", "-CAcreateserial",
                 "-out", f"{name}.crt", "-days", "2", "-extfile", "san.ext", cwd=d)  # fmt: skip
    return d


def test_https_with_client_certificates(pki):
    settings = ConsoleSettings(
        listen="127.0.0.1:0", tls_cert=pki / "server.crt", tls_key=pki / "server.key", tls_ca=pki / "ca.crt"
    )
    assert not settings.needs_token
    server = ConsoleServer(settings, ConsoleState(["pepper1"]), Auth("")).start()
    try:
        assert server.url.startswith("https://127.0.0.1:")
        ctx = ssl.create_default_context(cafile=str(pki / "ca.crt"))
        ctx.load_cert_chain(str(pki / "client.crt"), str(pki / "client.key"))
        assert httpx.get(f"{server.url}api/state", verify=ctx).json()["mode"] == "live"
        no_cert = ssl.create_default_context(cafile=str(pki / "ca.crt"))
        with pytest.raises(httpx.HTTPError):
            httpx.get(f"{server.url}api/state", verify=no_cert)
    finally:
        server.stop()
