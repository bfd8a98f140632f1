"""Settings of the console: the ``[console]`` table of a host file, MEDGEST_CONSOLE__*,
``--set``, and the command's own flags (``--listen``, ``--robot``), in that order.

Loopback by default. Any other listen address needs a token (``token``, or one made
and printed at start) or TLS with client certificates (``tls_ca``: only holders of a
site certificate can open the page at all).
"""

from __future__ import annotations

import ipaddress
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from common import keys

DEFAULT_LISTEN = "127.0.0.1:8080"


def split_listen(listen: str) -> tuple[str, int]:
    """("host", port) of HOST:PORT (IPv6 as [::1]:PORT); ValueError with what is accepted."""
    host, sep, port = listen.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 <= int(port) < 65536:
        raise ValueError(
            f"listen {listen!r} must be HOST:PORT with a port 0-65535 (0: any free one), e.g. {DEFAULT_LISTEN}"
        )
    return host.strip("[]"), int(port)


def is_loopback_host(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


class ConsoleSettings(BaseModel):
    model_config = ConfigDict(extra="forbid")

    listen: str = Field(DEFAULT_LISTEN, description="HOST:PORT of the web page (loopback unless a token or TLS)")
    robots: list[str] = Field(default_factory=list, description="robot ids to follow (default: the transport's)")
    token: str = Field("", description="secret the page asks for; made and printed at start off loopback if empty")
    tls_cert: Path | None = Field(None, description="PEM certificate: serve https/wss")
    tls_key: Path | None = Field(None, description="PEM private key of tls_cert")
    tls_ca: Path | None = Field(None, description="PEM CA: browsers must show a certificate it signed (mutual TLS)")
    hostnames: list[str] = Field(
        default_factory=list,
        description="names the page is also reached by (a DNS name of the console host); others are refused",
    )
    max_rows: int = Field(200, ge=10, le=5000, description="utterances kept per robot")
    command_timeout_s: float = Field(
        2.0, gt=0, le=30, description="an operator command motion/state has not confirmed by then is refused"
    )
    camera_fps: float = Field(5.0, gt=0, le=30, description="camera frames sent to the page per second at most")
    camera_width: int = Field(
        320, ge=0, le=4096, description="frames wider than this are shown at about this width (0: as they come)"
    )
    max_update_hz: float = Field(30.0, gt=0, le=200, description="updates sent to one page per second at most")

    @field_validator("listen")
    @classmethod
    def _listen(cls, v: str) -> str:
        split_listen(v)
        return v

    @field_validator("robots")
    @classmethod
    def _robots(cls, v: list[str]) -> list[str]:
        return [keys.check_robot(r) for r in dict.fromkeys(v)]

    @field_validator("token")
    @classmethod
    def _token(cls, v: str) -> str:
        if v and (len(v) < 16 or not v.isprintable() or " " in v):
            raise ValueError("token must be at least 16 printable characters without spaces")
        return v

    @field_validator("tls_cert", "tls_key", "tls_ca")
    @classmethod
    def _pem(cls, v: Path | None) -> Path | None:
        if v is not None and not v.is_file():
            raise ValueError(f"{v} does not exist")
        return v

    @model_validator(mode="after")
    def _tls_pair(self) -> ConsoleSettings:
        if (self.tls_cert is None) != (self.tls_key is None):
            raise ValueError("tls_cert and tls_key go together")
        if self.tls_ca is not None and self.tls_cert is None:
            raise ValueError("tls_ca needs tls_cert and tls_key")
        return self

    @property
    def host(self) -> str:
        return split_listen(self.listen)[0]

    @property
    def port(self) -> int:
        return split_listen(self.listen)[1]

    @property
    def tls(self) -> bool:
        return self.tls_cert is not None

    @property
    def needs_token(self) -> bool:
        """Off loopback without client certificates, the page is behind a token."""
        return not is_loopback_host(self.host) and self.tls_ca is None

    @property
    def allowed_hosts(self) -> list[str]:
        """Host header values the page answers to: its address (loopback: every loopback
        name) and ``hostnames``; any when it listens on every address (then behind a token)."""
        if self.host in ("0.0.0.0", "::"):
            return ["*"]
        own = ["127.0.0.1", "localhost", "::1"] if is_loopback_host(self.host) else [self.host]
        return [*own, *self.hostnames]

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"{'https' if self.tls else 'http'}://{host}:{self.port}/"
