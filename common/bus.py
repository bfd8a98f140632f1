"""The Zenoh side of every service: one session factory, the same transport flags
for every command, typed publish/subscribe with rejection counting, liveliness.

Services keep their logic in a pure core and use ``Bus`` as a thin adapter:
``bus.publish(stream, msg)`` and ``bus.subscribe(stream, Model, handler)``.
Malformed payloads never reach a handler: they are logged, counted in
``bus.counters['rejected']`` and the service keeps running.

Across hosts (deploy/): ``tls`` gives every link mutual TLS with the site's
certificates, ``acl`` (on the router) the access control by certificate name
(common.secure). Recoverable streams (common.qos) travel over Zenoh's advanced
publisher/subscriber: history for restarted subscribers, miss detection and
recovery after a link cut; gaps that cannot be filled are counted as
``missed.<stream>``.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import threading
import time
import uuid
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any, Literal, TypeVar

import zenoh
import zenoh.ext as zext
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from common import keys
from common.codec import DecodeError, decode, encode
from common.messages import Message
from common.qos import qos_for
from common.secure import AclHost, TlsFiles, acl_json, tls_json

log = logging.getLogger(__name__)
M = TypeVar("M", bound=Message)

DEFAULT_LOOPBACK = "tcp/127.0.0.1:7447"


class TransportConfig(BaseModel):
    """How a process joins the bus. The same for every medgest command."""

    model_config = ConfigDict(extra="forbid")
    mode: Literal["peer", "client", "router"] = Field(
        "peer", description="zenoh mode: peer (one machine), client (LAN host), router"
    )
    connect: list[str] = Field(default_factory=list, description="endpoints to connect to, e.g. tcp/10.0.0.2:7447")
    listen: list[str] = Field(default_factory=list, description="endpoints to listen on")
    config: Path | None = Field(None, description="a zenoh JSON5 config file; flags override it")
    multicast_scouting: bool = Field(False, description="find peers by multicast (off: explicit endpoints)")
    robot: str = Field("pepper1", description="robot id: the <robot> in medgest/<robot>/...")
    tls: TlsFiles | None = Field(
        None,
        description="mutual TLS with the site CA: a tls table with ca, cert, key; "
        "then links are tls/ (tcp/ only on loopback)",
    )
    acl: dict[str, AclHost] | None = Field(
        None, description="router only: certificate name -> {role, robots}; everything else is denied (common.secure)"
    )
    lease_ms: int | None = Field(
        None, ge=500, le=600_000, description="session lease: a silent link is declared dead after it (zenoh: 10000)"
    )
    reconnect_max_ms: int = Field(
        1000, ge=50, le=60_000, description="longest wait between two attempts to (re)connect an endpoint"
    )

    @field_validator("connect", "listen")
    @classmethod
    def _endpoints(cls, v: list[str]) -> list[str]:
        for e in v:
            if "/" not in e:
                raise ValueError(f"endpoint {e!r} must look like tcp/HOST:PORT (or tls/..., udp/...)")
        return v

    @field_validator("robot")
    @classmethod
    def _robot(cls, v: str) -> str:
        return keys.check_robot(v, allow_any=True)

    @model_validator(mode="after")
    def _tls_everywhere(self) -> TransportConfig:
        if self.tls is not None:
            plain = [e for e in (*self.connect, *self.listen) if not e.startswith("tls/") and not is_loopback(e)]
            if plain:
                raise ValueError(
                    "with tls set every endpoint must be tls/HOST:PORT (or tcp/ on loopback, "
                    f"for this host's own processes), got {plain[0]!r}"
                )
        if self.acl and self.tls is None:
            raise ValueError("acl needs tls: the router knows hosts by their certificate names")
        return self


def sample_age(sample: zenoh.Sample) -> float | None:
    """Seconds since the sample was published (its zenoh timestamp, on this host's clock);
    None when it carries no timestamp."""
    ts = sample.timestamp
    if ts is None:
        return None
    return time.time() - ts.get_time().timestamp()


def has_subscribers(publisher: Any) -> bool:
    """Whether a zenoh publisher has a matching subscriber now (zenoh's stubs type
    ``matching_status`` as a bool; it is a MatchingStatus)."""
    return bool(publisher.matching_status.matching)


def is_loopback(endpoint: str) -> bool:
    """tcp/127.x.x.x:PORT, tcp/localhost:PORT or tcp/[::1]:PORT: reachable from this host only."""
    proto, _, rest = endpoint.partition("/")
    host = rest.rsplit(":", 1)[0].strip("[]").split("#")[0]
    return proto == "tcp" and (host.startswith("127.") or host in ("localhost", "::1"))


def add_transport_args(parser: argparse.ArgumentParser) -> None:
    """The transport flags every service and tool accepts (style.md #5)."""
    g = parser.add_argument_group("transport")
    g.add_argument("--mode", choices=["peer", "client", "router"], default=None, help="zenoh mode (default peer)")
    g.add_argument(
        "--connect",
        action="append",
        default=None,
        metavar="ENDPOINT",
        help="endpoint to connect to (repeatable), e.g. tcp/127.0.0.1:7447",
    )
    g.add_argument(
        "--listen", action="append", default=None, metavar="ENDPOINT", help="endpoint to listen on (repeatable)"
    )
    g.add_argument("--zenoh-config", dest="zenoh_config", default=None, metavar="FILE", help="zenoh JSON5 config file")
    g.add_argument(
        "--multicast-scouting", action="store_true", default=None, help="discover peers by multicast (off by default)"
    )
    g.add_argument("--robot", default=None, help="robot id (default pepper1)")
    g.add_argument("--tls-ca", dest="tls_ca", default=None, metavar="PEM", help="site CA certificate (mutual TLS)")
    g.add_argument("--tls-cert", dest="tls_cert", default=None, metavar="PEM", help="this host's certificate")
    g.add_argument("--tls-key", dest="tls_key", default=None, metavar="PEM", help="this host's private key")


def _resolve_paths(base: dict[str, Any], folder: Path) -> dict[str, Any]:
    """Paths in a settings file are relative to the file's folder."""
    out = dict(base)

    def fix(v: Any) -> Any:
        return str(folder / v) if isinstance(v, str) and not Path(v).is_absolute() else v

    if isinstance(out.get("tls"), dict):
        out["tls"] = {k: (fix(v) if k in ("ca", "cert", "key") else v) for k, v in out["tls"].items()}
    if "config" in out:
        out["config"] = fix(out["config"])
    return out


def transport_from_args(args: argparse.Namespace, base: dict[str, Any] | None = None) -> TransportConfig:
    """Flags override ``base`` (from a settings file), which overrides defaults.
    MEDGEST_CONNECT / MEDGEST_LISTEN / MEDGEST_MODE / MEDGEST_ROBOT fill what neither gives."""
    data: dict[str, Any] = {}
    env = os.environ
    if env.get("MEDGEST_MODE"):
        data["mode"] = env["MEDGEST_MODE"]
    if env.get("MEDGEST_CONNECT"):
        data["connect"] = [e for e in env["MEDGEST_CONNECT"].split(",") if e]
    if env.get("MEDGEST_LISTEN"):
        data["listen"] = [e for e in env["MEDGEST_LISTEN"].split(",") if e]
    if env.get("MEDGEST_ROBOT"):
        data["robot"] = env["MEDGEST_ROBOT"]
    settings_file = getattr(args, "settings", None)
    if base and settings_file:
        base = _resolve_paths(base, Path(settings_file).resolve().parent)
    data.update(base or {})
    tls_flags = {k: getattr(args, f"tls_{k}", None) for k in ("ca", "cert", "key")}
    if any(tls_flags.values()):
        tls = dict(data.get("tls") or {})
        tls.update({k: v for k, v in tls_flags.items() if v})
        data["tls"] = tls
    for flag, field in (
        ("mode", "mode"),
        ("connect", "connect"),
        ("listen", "listen"),
        ("zenoh_config", "config"),
        ("multicast_scouting", "multicast_scouting"),
        ("robot", "robot"),
    ):
        value = getattr(args, flag, None)
        if value is not None:
            data[field] = value
    return TransportConfig.model_validate(data)


def zenoh_config(t: TransportConfig, hub: bool = True) -> zenoh.Config:
    """Build the zenoh.Config for a transport (JSON5 values, platform-notes.md).

    With no endpoints at all (one machine, no flags) the process either becomes the
    loopback hub on 127.0.0.1:7447 (``hub=True``) or listens on a free port and
    connects to the hub; gossip then links every peer to every other."""
    conf = zenoh.Config.from_file(str(t.config)) if t.config else zenoh.Config()
    conf.insert_json5("mode", json.dumps(t.mode))
    conf.insert_json5("scouting/multicast/enabled", json.dumps(t.multicast_scouting))
    if t.connect:
        conf.insert_json5("connect/endpoints", json.dumps(t.connect))
    if t.listen:
        conf.insert_json5("listen/endpoints", json.dumps(t.listen))
    elif t.mode == "peer" and not t.connect and not t.config:
        # one machine, no flags: every process meets on the loopback endpoint; the first
        # to start listens there, the others connect to it
        if hub:
            conf.insert_json5("listen/endpoints", json.dumps([DEFAULT_LOOPBACK]))
        else:
            conf.insert_json5("listen/endpoints", json.dumps(["tcp/127.0.0.1:0"]))
            conf.insert_json5("connect/endpoints", json.dumps([DEFAULT_LOOPBACK]))
    conf.insert_json5("timestamping/enabled", json.dumps(True))
    if t.tls is not None:
        conf.insert_json5("transport/link/tls", json.dumps(tls_json(t.tls)))
        # TLS between hosts; plain TCP only where the config names loopback endpoints
        local = any(is_loopback(e) for e in (*t.connect, *t.listen))
        conf.insert_json5("transport/link/protocols", json.dumps(["tls", "tcp"] if local else ["tls"]))
        # no gossip: a process must not learn of, and dial, another host's loopback
        # endpoints (or any path around the site router and its access control)
        conf.insert_json5("scouting/gossip/enabled", json.dumps(False))
        if not t.listen:  # zenoh's default listener is tcp/[::], which TLS-only links refuse
            conf.insert_json5("listen/endpoints", json.dumps([]))
    if t.acl:
        conf.insert_json5("access_control", json.dumps(acl_json(t.acl)))
    if t.lease_ms is not None:
        conf.insert_json5("transport/link/tx/lease", json.dumps(t.lease_ms))
    if t.connect:
        conf.insert_json5(
            "connect/retry",
            json.dumps(
                {
                    "period_init_ms": min(100, t.reconnect_max_ms),
                    "period_max_ms": t.reconnect_max_ms,
                    "period_increase_factor": 2,
                }
            ),
        )
    return conf


def open_session(t: TransportConfig) -> zenoh.Session:
    """Open a zenoh session; ConnectionError with zenoh's reason on failure."""
    try:
        return zenoh.open(zenoh_config(t, hub=True))
    except zenoh.ZError as exc:
        implicit = t.mode == "peer" and not (t.connect or t.listen or t.config)
        if not (implicit and "in use" in str(exc)):
            raise ConnectionError(f"cannot open zenoh session: {exc}") from None
    try:
        return zenoh.open(zenoh_config(t, hub=False))
    except zenoh.ZError as exc:
        raise ConnectionError(f"cannot open zenoh session: {exc}") from None


class Bus:
    """A zenoh session plus typed helpers; use as a context manager."""

    def __init__(self, transport: TransportConfig, service: str, session: zenoh.Session | None = None):
        self.transport = transport
        self.robot = transport.robot
        self.service = service
        self.instance = uuid.uuid4().hex[:8]
        self.counters: Counter[str] = Counter()
        self.last_reject = ""
        self._lock = threading.Lock()
        self._session = session
        self._own_session = session is None
        self._publishers: dict[str, Any] = {}
        self._handles: list[Any] = []
        self._tokens: list[Any] = []

    # -- lifecycle -----------------------------------------------------------
    def __enter__(self) -> Bus:
        if self._session is None:
            self._session = open_session(self.transport)
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        for h in self._handles:
            try:
                h.undeclare()
            except Exception:
                pass
        self._handles.clear()
        for p in self._publishers.values():
            try:
                p.undeclare()
            except Exception:
                pass
        self._publishers.clear()
        for t in self._tokens:
            try:
                t.undeclare()
            except Exception:
                pass
        self._tokens.clear()
        if self._session is not None and self._own_session:
            self._session.close()
        self._session = None

    @property
    def session(self) -> zenoh.Session:
        if self._session is None:
            raise RuntimeError("bus is not open; use it in a with block")
        return self._session

    # -- liveliness ----------------------------------------------------------
    def announce(self, robot: str | None = None) -> None:
        """Declare this service's liveliness token (medgest/<robot>/alive/<svc>/<id>); a
        process that serves a few named robots calls it once per robot (an ``all`` token
        is for a host whose role serves every robot)."""
        robot = robot or (self.robot if self.robot != keys.ANY_ROBOT else "all")
        key = keys.alive_key(robot, self.service, self.instance)
        self._tokens.append(self.session.liveliness().declare_token(key))

    # -- publish / subscribe -------------------------------------------------
    def publish(self, stream: str, msg: Message, robot: str | None = None) -> None:
        key = keys.key(robot or msg.robot, stream)
        self._publisher(key, stream).put(encode(msg))
        with self._lock:
            self.counters[f"published.{stream}"] += 1

    def publish_raw(self, key: str, payload: bytes) -> None:
        """Publish bytes as they are (replay); QoS from the key's stream."""
        self._publisher(key, "/".join(key.split("/")[2:])).put(payload)

    def _publisher(self, key: str, stream: str) -> Any:
        pub = self._publishers.get(key)
        if pub is None:
            q = qos_for(stream)
            if q.recoverable:
                pub = zext.declare_advanced_publisher(
                    self.session,
                    key,
                    congestion_control=q.congestion,
                    priority=q.priority,
                    express=q.express,
                    cache=zext.CacheConfig(max_samples=q.history),
                    # periodic, not sporadic: a sporadic heartbeat goes out once after a sample, so
                    # a lease lapse that swallows both leaves the subscriber unaware it missed one
                    sample_miss_detection=zext.MissDetectionConfig(heartbeat=q.heartbeat_s),  # type: ignore[call-arg]
                    publisher_detection=True,
                )
            else:
                pub = self.session.declare_publisher(
                    key, congestion_control=q.congestion, priority=q.priority, express=q.express
                )
            self._publishers[key] = pub
        return pub

    def count(self, name: str, n: int = 1) -> None:
        """Add ``n`` to the counter ``name`` (published in the ServiceState)."""
        with self._lock:
            self.counters[name] += n

    def note_max(self, name: str, value: int) -> None:
        """Keep in the counter ``name`` the largest ``value`` seen."""
        with self._lock:
            if value > self.counters[name]:
                self.counters[name] = value

    def reject(self, stream: str, reason: str) -> None:
        """Count and log a rejected input (also for rejections made by a core)."""
        with self._lock:
            self.counters["rejected"] += 1
            self.counters[f"rejected.{stream}"] += 1
            self.last_reject = f"{stream}: {reason}"
        log.warning("rejected message on %s: %s", stream, reason)

    def subscribe(
        self,
        stream: str,
        model: type[M],
        handler: Callable[[M], None],
        robot: str | None = None,
        on_expired: Callable[[M, float], None] | None = None,
    ) -> None:
        """Call ``handler(msg)`` for each valid message; reject the rest.

        On a recoverable stream, a sample published (its zenoh timestamp, against this
        host's clock) longer ago than the stream's ``max_age_s`` is history the transport
        delivered past its window (zenoh-ext hands a restarted subscriber its whole cache
        when every sample in it is older than that): it never reaches ``handler``; it is
        counted as ``expired.<stream>`` and given to ``on_expired(msg, age_s)`` if set."""
        key = keys.key(robot or self.robot, stream)
        q = qos_for(stream)
        max_age = q.max_age_s if q.recoverable else None  #: checked only where history exists

        def on_sample(sample: zenoh.Sample) -> None:
            try:
                msg = decode(sample.payload.to_bytes(), model)
            except DecodeError as exc:
                self.reject(stream, str(exc))
                return
            source_robot = keys.robot_of(str(sample.key_expr))
            if source_robot is not None and source_robot != msg.robot:
                self.reject(stream, f"robot {msg.robot!r} in a message on {sample.key_expr}")
                return
            age = sample_age(sample) if max_age is not None else None
            if age is not None and max_age is not None and age > max_age:
                with self._lock:
                    self.counters["expired"] += 1
                    self.counters[f"expired.{stream}"] += 1
                log.info("%s from %.1f s ago is past its %.0f s window", stream, age, max_age)
                if on_expired is not None:
                    self._call(stream, on_expired, msg, age)
                return
            with self._lock:
                self.counters[f"received.{stream}"] += 1
            self._call(stream, handler, msg)

        self._declare_subscriber(key, stream, on_sample)

    def _call(self, stream: str, fn: Callable[..., None], *args: object) -> None:
        try:
            fn(*args)
        except Exception:
            with self._lock:
                self.counters["handler_errors"] += 1
            log.exception("handler for %s failed", stream)

    def _declare_subscriber(self, key: str, stream: str, on_sample: Callable[[zenoh.Sample], None]) -> None:
        q = qos_for(stream)
        if not q.recoverable:
            self._handles.append(self.session.declare_subscriber(key, on_sample))
            return
        sub = zext.declare_advanced_subscriber(
            self.session,
            key,
            on_sample,
            history=zext.HistoryConfig(detect_late_publishers=True, max_samples=q.history, max_age=q.max_age_s),
            recovery=zext.RecoveryConfig(periodic_queries=None, heartbeat=True),
        )
        self._handles.append(sub)
        self._handles.insert(0, sub.sample_miss_listener(lambda miss: self._missed(stream, miss.nb)))

    def _missed(self, stream: str, n: int) -> None:
        with self._lock:
            self.counters["missed"] += n
            self.counters[f"missed.{stream}"] += n
        log.warning("%d sample(s) on %s were lost and could not be recovered", n, stream)

    def subscribe_raw(self, key_expr: str, handler: Callable[[zenoh.Sample], None]) -> None:
        self._handles.append(self.session.declare_subscriber(key_expr, handler))

    def snapshot(self) -> dict[str, int]:
        with self._lock:
            return dict(self.counters)
