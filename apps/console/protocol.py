"""What a page may send over the websocket, validated before anything happens.

Only these messages exist; anything else (not JSON, an unknown type, an extra
field, a command ``medgest motion`` does not have) is a ``ProtocolError`` with a
one-line reason that the page shows and the log records. A command becomes the
same ``MotionCommand`` that ``medgest motion`` publishes, nothing more.
"""

from __future__ import annotations

import json
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, ValidationError

MAX_MESSAGE_BYTES = 4096


class ProtocolError(ValueError):
    """A page message that cannot be used; one line."""


class _In(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class CommandIn(_In):
    type: Literal["command"]
    robot: str = Field(pattern=r"^[A-Za-z0-9_\-]{1,64}$")
    command: Literal["activate", "deactivate", "estop", "release"]
    reason: str = Field("console", max_length=200, pattern=r"^[^\x00-\x1f\x7f]*$")
    id: str = Field("", max_length=64, pattern=r"^[A-Za-z0-9_\-.:]*$")


class SeekIn(_In):
    """Replay only: show the recording as it stood ``t`` seconds after its start."""

    type: Literal["seek"]
    t: float = Field(ge=0, allow_inf_nan=False)


class PlayIn(_In):
    """Replay only: play from where the timeline stands (speed 0: pause)."""

    type: Literal["play"]
    speed: float = Field(ge=0, le=16, allow_inf_nan=False)


class AckIn(_In):
    """The page has drawn update ``rev`` (``what`` "update") or the last batch of camera
    frames ("frame"): the server sends the next of that kind only then, so a slow page
    gets the newest state when it is ready, never a queue of old ones."""

    type: Literal["ack"]
    rev: int = Field(ge=0)
    what: Literal["update", "frame"] = "update"


PageIn = CommandIn | SeekIn | PlayIn | AckIn
PageMessage = Annotated[PageIn, Field(discriminator="type")]
_ADAPTER: TypeAdapter[PageIn] = TypeAdapter(PageMessage)


def parse(text: str | bytes) -> PageIn:
    if len(text) > MAX_MESSAGE_BYTES:
        raise ProtocolError(f"message of {len(text)} bytes is over {MAX_MESSAGE_BYTES}")
    try:
        data = json.loads(text)
    except (ValueError, UnicodeDecodeError):
        raise ProtocolError("message is not JSON") from None
    if not isinstance(data, dict) or "type" not in data:
        raise ProtocolError('message must be a JSON object with a "type" (command, seek, play or ack)')
    try:
        return _ADAPTER.validate_python(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = [str(p) for p in err.get("loc", ())][1:]  # the first is the message's type
        where = ".".join(loc) or "message"
        if err.get("type") == "union_tag_invalid":
            raise ProtocolError(
                f"unknown message type {data.get('type')!r}; accepted: command, seek, play, ack"
            ) from None
        if err.get("type") == "extra_forbidden":
            why = f"{where}: unknown field"
        else:
            why = f"{where}: {err.get('msg', 'invalid')}"
        raise ProtocolError(f"{data.get('type')} message: {why}") from None
