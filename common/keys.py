"""Every key expression of medgest is built here: ``medgest/<robot>/<stream>``.

Streams are named by constants so a typo is an AttributeError, not a silent
subscription to nothing. ``robot="*"`` gives a wildcard for multi-robot services.
"""

from __future__ import annotations

import re

PREFIX = "medgest"
ANY_ROBOT = "*"

AUDIO = "audio/chunk"
CAMERA = "camera/frame"
UTTERANCE = "asr/utterance"
LABEL = "gsd/label"
MIMIC_TRAJECTORY = "mimic/trajectory"
SGEN_TRAJECTORY = "sgen/trajectory"
SGEN_BVH = "sgen/bvh"  #: medgest/<robot>/sgen/bvh/<utterance id>: BVH text from an external generator
MOTION_COMMAND = "motion/command"
MOTION_STATE = "motion/state"
MOTION_SENT = "motion/sent"
MOTION_OUTCOME = "motion/outcome"
SERVICE_STATE = "state"  #: medgest/<robot>/state/<service>
ALIVE = "alive"  #: medgest/<robot>/alive/<service>/<instance>

STREAMS = (
    AUDIO,
    CAMERA,
    UTTERANCE,
    LABEL,
    MIMIC_TRAJECTORY,
    SGEN_TRAJECTORY,
    SGEN_BVH,
    MOTION_COMMAND,
    MOTION_STATE,
    MOTION_SENT,
    MOTION_OUTCOME,
)
SERVICES = ("asr", "gsd", "mimic", "sgen", "motion")

_ROBOT_RE = re.compile(r"^[A-Za-z0-9_\-]{1,64}$")


def check_robot(robot: str, allow_any: bool = False) -> str:
    if allow_any and robot == ANY_ROBOT:
        return robot
    if not _ROBOT_RE.match(robot):
        raise ValueError(f"robot id {robot!r} must be 1-64 of A-Z a-z 0-9 _ -")
    return robot


def key(robot: str, stream: str) -> str:
    """The key of ``stream`` for ``robot`` (or all robots with ``"*"``)."""
    if stream not in STREAMS:
        raise ValueError(f"unknown stream {stream!r}; known: {', '.join(STREAMS)}")
    return f"{PREFIX}/{check_robot(robot, allow_any=True)}/{stream}"


def state_key(robot: str, service: str) -> str:
    return f"{PREFIX}/{check_robot(robot, allow_any=True)}/{SERVICE_STATE}/{service}"


def alive_key(robot: str, service: str, instance: str) -> str:
    return f"{PREFIX}/{check_robot(robot, allow_any=True)}/{ALIVE}/{service}/{instance}"


def alive_pattern(robot: str = ANY_ROBOT) -> str:
    return f"{PREFIX}/{check_robot(robot, allow_any=True)}/{ALIVE}/**"


def parse_alive(key_expr: str) -> tuple[str, str, str] | None:
    """(robot, service, instance) of a liveliness key, or None."""
    parts = str(key_expr).split("/")
    if len(parts) == 5 and parts[0] == PREFIX and parts[2] == ALIVE:
        return parts[1], parts[3], parts[4]
    return None


def robot_of(key_expr: str) -> str | None:
    parts = str(key_expr).split("/")
    return parts[1] if len(parts) >= 3 and parts[0] == PREFIX else None
