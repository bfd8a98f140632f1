"""msgpack codec: a message is a map with its type name; numpy arrays travel as
typed binary (ext type 1: dtype, shape, raw little-endian bytes), never as lists.

``decode`` raises ``DecodeError`` with a reason a log line can carry; it never
lets a msgpack or pydantic exception escape.
"""

from __future__ import annotations

from typing import Any, TypeVar, overload

import msgpack
import numpy as np
from pydantic import ValidationError

from common.messages import MESSAGE_TYPES, Message

_EXT_NDARRAY = 1
_ALLOWED_DTYPES = {"|u1", "<i2", "<i4", "<i8", "<f4", "<f8", "|b1"}
MAX_PAYLOAD = 64 * 1024 * 1024
M = TypeVar("M", bound=Message)


class DecodeError(ValueError):
    """A payload that is not a valid message of the expected type."""


def _pack_default(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        a = np.ascontiguousarray(obj)
        if a.dtype.byteorder == ">":
            a = a.astype(a.dtype.newbyteorder("<"))
        dt = a.dtype.str
        if dt not in _ALLOWED_DTYPES:
            raise TypeError(f"cannot encode arrays of dtype {a.dtype}")
        header = msgpack.packb([dt, list(a.shape)])
        return msgpack.ExtType(_EXT_NDARRAY, header + a.tobytes())
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    if hasattr(obj, "value") and isinstance(obj.value, str):  # Enum
        return obj.value
    raise TypeError(f"cannot encode {type(obj).__name__}")


def _ext_hook(code: int, data: bytes) -> Any:
    if code != _EXT_NDARRAY:
        raise DecodeError(f"unknown msgpack ext type {code}")
    unpacker = msgpack.Unpacker(raw=False)
    unpacker.feed(data)
    try:
        dt, shape = unpacker.unpack()
    except Exception as exc:
        raise DecodeError(f"bad array header: {exc}") from None
    offset = unpacker.tell()
    if (
        dt not in _ALLOWED_DTYPES
        or not isinstance(shape, list)
        or not all(isinstance(s, int) and s >= 0 for s in shape)
    ):
        raise DecodeError(f"bad array header dtype={dt!r} shape={shape!r}")
    dtype = np.dtype(dt)
    count = int(np.prod(shape)) if shape else 1
    body = data[offset:]
    if len(body) != count * dtype.itemsize:
        raise DecodeError(f"array body is {len(body)} bytes, header says {count * dtype.itemsize}")
    return np.frombuffer(body, dtype=dtype).reshape(shape)


def encode(msg: Message) -> bytes:
    """Encode a message (its fields plus ``_type``) to msgpack bytes."""
    body = {"_type": msg.TYPE}
    for name in type(msg).model_fields:
        value = getattr(msg, name)
        if isinstance(value, Message):
            value = _fields(value)
        elif isinstance(value, list) and value and isinstance(value[0], Message):
            value = [_fields(v) for v in value]
        body[name] = value
    return msgpack.packb(body, default=_pack_default, use_bin_type=True)


def _fields(msg: Message) -> dict[str, Any]:
    return {name: getattr(msg, name) for name in type(msg).model_fields}


@overload
def decode(payload: bytes, expected: type[M]) -> M: ...


@overload
def decode(payload: bytes, expected: None = None) -> Message: ...


def decode(payload: bytes, expected: type[Message] | None = None) -> Message:
    """Decode bytes into a validated message; ``expected`` restricts the type."""
    if len(payload) > MAX_PAYLOAD:
        raise DecodeError(f"payload of {len(payload)} bytes exceeds {MAX_PAYLOAD}")
    try:
        body = msgpack.unpackb(payload, ext_hook=_ext_hook, raw=False, strict_map_key=True)
    except DecodeError:
        raise
    except Exception as exc:
        raise DecodeError(f"undecodable msgpack: {type(exc).__name__}: {exc}") from None
    if not isinstance(body, dict):
        raise DecodeError(f"expected a map, got {type(body).__name__}")
    type_name = body.pop("_type", None)
    cls = MESSAGE_TYPES.get(type_name) if isinstance(type_name, str) else None
    if cls is None:
        raise DecodeError(f"unknown message type {type_name!r}")
    if expected is not None and cls is not expected:
        raise DecodeError(f"expected {expected.TYPE}, got {type_name}")
    try:
        return cls.model_validate(body)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first.get("loc", ())) or type_name
        raise DecodeError(f"invalid {type_name}: {where}: {first.get('msg')}") from None
