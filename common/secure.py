"""Security of the bus across hosts: mutual TLS and the router's access control.

Every link between hosts is TLS with a certificate from the site CA on both ends
(``deploy/make-certs.sh``); a process without one cannot open a link at all, so it
gets nothing and can send nothing. On top of that the router filters every message
by the common name of the certificate it came over (Zenoh access control, default
deny): each host has a *role* (below) that says which streams it may publish and
which it may subscribe to, for which robots. A host whose name is not in the table,
or a message its role does not allow, is dropped by the router.

The host file of the site router names the hosts::

    [router.acl]
    robot-pepper1 = { role = "robot", robots = ["pepper1"] }
    gpu-pc = { role = "gpu" }            # robots = ["*"]: serves every robot

Each host runs its own router (the ``[router]`` table of its host file): its services
reach it over loopback, and it alone holds the TLS link to the site router, so a
link cut leaves a host's own processes talking, and audio and camera frames never
leave the robot host unless a host allowed to read them subscribes.

``medgest secure acl FILE`` prints the access-control JSON made from a host file;
``medgest secure zenoh-config FILE`` the whole zenoh config of its router (for a site
that runs ``zenohd -c``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator

from common import keys


class TlsFiles(BaseModel):
    """The PEM files of one host: the site CA, its certificate and its private key."""

    model_config = ConfigDict(extra="forbid")
    ca: Path = Field(description="site CA certificate (ca.crt from make-certs.sh)")
    cert: Path = Field(description="this host's certificate (HOST.crt)")
    key: Path = Field(description="this host's private key (HOST.key)")
    verify_name: bool = Field(True, description="check that the router's certificate names the address connected to")

    @field_validator("ca", "cert", "key")
    @classmethod
    def _readable(cls, v: Path) -> Path:
        if not v.is_file():
            raise ValueError(f"{v} does not exist (make it with deploy/make-certs.sh)")
        try:
            with v.open("rb") as fh:
                head = fh.read(64)
        except OSError as exc:
            raise ValueError(f"cannot read {v}: {exc.strerror}") from None
        if b"-----BEGIN" not in head:
            raise ValueError(f"{v} is not a PEM file")
        return v


def tls_json(t: TlsFiles) -> dict[str, Any]:
    """The ``transport/link/tls`` section: the same key pair to listen and to connect,
    client certificates required (mTLS)."""
    return {
        "root_ca_certificate": str(t.ca),
        "listen_certificate": str(t.cert),
        "listen_private_key": str(t.key),
        "connect_certificate": str(t.cert),
        "connect_private_key": str(t.key),
        "enable_mtls": True,
        "verify_name_on_connect": t.verify_name,
    }


@dataclass(frozen=True)
class Role:
    """What a host may do on the bus, per robot it is allowed for."""

    publish: tuple[str, ...]
    subscribe: tuple[str, ...]
    doc: str
    #: services (and tools) it runs: the only ones it may announce (liveliness) and
    #: publish a ServiceState for, and only for its robots
    services: tuple[str, ...] = ()


_MOTION_OUT = (keys.MOTION_STATE, keys.MOTION_SENT, keys.MOTION_OUTCOME)
ROLES: dict[str, Role] = {
    # next to the robot: sensor bridge, asr, mimic, the arbiter, the operator's commands
    "robot": Role(
        publish=(keys.AUDIO, keys.CAMERA, keys.UTTERANCE, keys.MIMIC_TRAJECTORY, keys.MOTION_COMMAND, *_MOTION_OUT),
        subscribe=(
            keys.AUDIO,
            keys.CAMERA,
            keys.UTTERANCE,
            keys.LABEL,
            keys.MIMIC_TRAJECTORY,
            keys.SGEN_TRAJECTORY,
            keys.MOTION_COMMAND,
            *_MOTION_OUT,
        ),
        doc="robot host: audio/camera bridge, asr, mimic, motion, operator commands",
        services=("asr", "mimic", "motion", "bridge", "asr-bridge", "camera", "record"),
    ),
    # the GPU PC: the classifier and the gesture generator (utterances carry their audio);
    # an external generator (services/sgen/HANDOFF.md), on this host or another GPU host
    # of this role, answers sgen with BVH text on sgen/bvh/<utterance id>
    "gpu": Role(
        publish=(keys.LABEL, keys.SGEN_TRAJECTORY, keys.SGEN_BVH),
        subscribe=(keys.UTTERANCE, keys.LABEL, keys.SGEN_BVH, keys.MOTION_OUTCOME),
        doc="GPU PC: gsd, sgen and an external gesture generator's BVH; reads sentences, never raw audio or camera",
        services=("gsd", "sgen"),
    ),
    # the operator console (apps/console): watches the robot's streams but not the
    # microphone's, and sends only what `medgest motion` sends
    "console": Role(
        publish=(keys.MOTION_COMMAND,),
        subscribe=(
            keys.CAMERA,
            keys.UTTERANCE,
            keys.LABEL,
            keys.MIMIC_TRAJECTORY,
            keys.SGEN_TRAJECTORY,
            keys.MOTION_COMMAND,
            *_MOTION_OUT,
        ),
        doc="operator console: reads sentences, labels, camera and motion, publishes operator commands only",
        services=("console",),
    ),
    # a dashboard: how motions ended, nothing clinical
    "monitor": Role(
        publish=(), subscribe=(keys.MOTION_STATE, keys.MOTION_OUTCOME), doc="dashboard: motion state and outcomes only"
    ),
}

# messages seen by the router, by who sends them (advanced pub/sub included: its
# cache queryable, heartbeats and liveliness live under <key>/@adv/...)
_PUB_IN = ["put", "delete", "declare_queryable", "reply", "liveliness_token"]
_PUB_OUT = ["declare_subscriber", "query", "declare_liveliness_subscriber", "liveliness_query"]
_SUB_IN = _PUB_OUT
_SUB_OUT = _PUB_IN
_ALL = sorted(set(_PUB_IN + _PUB_OUT))


class AclHost(BaseModel):
    """One host of the site, known by its certificate's common name."""

    model_config = ConfigDict(extra="forbid")
    role: str = Field(description=f"one of {', '.join(ROLES)}")
    robots: list[str] = Field(
        default_factory=lambda: [keys.ANY_ROBOT], description='robot ids this host serves ("*" = all)'
    )

    @field_validator("role")
    @classmethod
    def _role(cls, v: str) -> str:
        if v not in ROLES:
            raise ValueError(f"unknown role {v!r}; accepted: {', '.join(ROLES)}")
        return v

    @field_validator("robots")
    @classmethod
    def _robots(cls, v: list[str]) -> list[str]:
        if not v:
            raise ValueError('robots must name at least one robot id (or "*")')
        return [keys.check_robot(r, allow_any=True) for r in v]


#: streams whose samples live below the stream's key (medgest/<robot>/sgen/bvh/<utterance id>)
_KEYED = frozenset({keys.SGEN_BVH})


def _keys_for(robots: list[str], streams: tuple[str, ...], any_robot: bool = False) -> list[str]:
    """Keys of ``streams`` for ``robots`` and their advanced pub/sub side keys (for a
    stream keyed by utterance, everything below its key). With
    ``any_robot`` also the ``*`` forms: a rule only applies to keys it includes, so
    the subscription of a service for every robot (``medgest/*/...``) must be listed
    as such to be announced to a robot host's publisher."""
    out = []
    for r in [*robots, keys.ANY_ROBOT] if any_robot and keys.ANY_ROBOT not in robots else robots:
        for s in streams:
            k = keys.key(r, s)
            out += [f"{k}/**"] if s in _KEYED else [k, f"{k}/@adv/**"]
    return out


def _service_keys(robots: list[str], services: tuple[str, ...]) -> list[str]:
    """Liveliness and state keys of ``services`` for ``robots`` (a service for every
    robot announces under ``all``, which ``*`` includes)."""
    out = []
    for r in robots:
        for svc in services:
            out += [keys.alive_key(r, svc, "*"), keys.state_key(r, svc)]
    return out


def acl_json(hosts: dict[str, AclHost]) -> dict[str, Any]:
    """The ``access_control`` section for a router: default deny; each host may use
    the streams of its role for its robots; every host may read liveliness and service
    states (counters, no clinical data), but may announce and publish a state only for
    the services its role runs, for its robots: a host cannot pass for another's gsd,
    and a monitor publishes nothing."""
    rules: list[dict[str, Any]] = []
    subjects: list[dict[str, Any]] = []
    policies: list[dict[str, Any]] = []
    common_keys = [f"{keys.PREFIX}/*/{keys.ALIVE}/**", f"{keys.PREFIX}/*/{keys.SERVICE_STATE}/*"]
    # in: only what a reader sends; out: everything (what is read, and the readers'
    # declarations a publisher needs to know its samples are wanted)
    for rid, flow, messages in (("common/read-in", "ingress", _SUB_IN), ("common/read-out", "egress", _ALL)):
        rules.append(
            {"id": rid, "permission": "allow", "flows": [flow], "messages": messages, "key_exprs": common_keys}
        )
    for cn, host in sorted(hosts.items()):
        role = ROLES[host.role]
        ids = ["common/read-in", "common/read-out"]
        if role.services:
            rid = f"{cn}/announce"
            rules.append(
                {
                    "id": rid,
                    "permission": "allow",
                    "flows": ["ingress"],
                    "messages": _PUB_IN,
                    "key_exprs": _service_keys(host.robots, role.services),
                }
            )
            ids.append(rid)
        for suffix, streams, flow, messages in (
            ("pub-in", role.publish, "ingress", _PUB_IN),
            ("pub-out", role.publish, "egress", _PUB_OUT),
            ("sub-in", role.subscribe, "ingress", _SUB_IN),
            ("sub-out", role.subscribe, "egress", _SUB_OUT),
        ):
            if not streams:
                continue
            rid = f"{cn}/{suffix}"
            # only declarations and queries go out to a publisher: those of a
            # subscriber for every robot must reach it too (no data flows that way)
            rules.append(
                {
                    "id": rid,
                    "permission": "allow",
                    "flows": [flow],
                    "messages": messages,
                    "key_exprs": _keys_for(host.robots, streams, any_robot=suffix == "pub-out"),
                }
            )
            ids.append(rid)
        subjects.append({"id": cn, "cert_common_names": [cn]})
        policies.append({"id": f"{cn}/policy", "rules": ids, "subjects": [cn]})
    return {"enabled": True, "default_permission": "deny", "rules": rules, "subjects": subjects, "policies": policies}
