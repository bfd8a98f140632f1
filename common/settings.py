"""Settings from file + environment + flags, validated by each service's model.

Precedence, lowest first: the model's defaults, the ``[<service>]`` table of a TOML
host file (``--settings FILE``), environment variables ``MEDGEST_<SERVICE>__<FIELD>``,
then ``--set FIELD=VALUE`` flags. Values are parsed as JSON when they can be
(``--set threshold=0.7``, ``--set 'connect=["tcp/h:7447"]'``), else kept as text.
A bad value raises ``SettingsError`` whose one line says what is accepted.
"""

from __future__ import annotations

import json
import os
import tomllib
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

S = TypeVar("S", bound=BaseModel)


class SettingsError(ValueError):
    """A settings file, variable or flag that cannot be used; one line."""


def read_host_file(path: str | Path | None) -> dict[str, Any]:
    if path is None:
        return {}
    p = Path(path)
    try:
        return tomllib.loads(p.read_text())
    except FileNotFoundError:
        raise SettingsError(f"settings file {p} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SettingsError(f"cannot read settings file {p}: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise SettingsError(f"settings file {p} is not valid TOML: {exc}") from None


def _parse_value(text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def describe_error(model: type[BaseModel], exc: ValidationError, section: str) -> str:
    err = exc.errors()[0]
    field = ".".join(str(p) for p in err.get("loc", ())) or "?"
    msg = err.get("msg", "invalid")
    if err.get("type") == "extra_forbidden":
        msg = f"unknown setting; accepted: {', '.join(model.model_fields)}"
    value = err.get("input")
    shown = "" if isinstance(value, dict) else f" (got {value!r})"
    return f"{section} settings: {field}: {msg}{shown}"


def load_settings(
    model: type[S],
    section: str,
    file: str | Path | None = None,
    overrides: list[str] | None = None,
    env: dict[str, str] | None = None,
) -> S:
    """Build ``model`` for ``section`` from the layered sources above."""
    data: dict[str, Any] = {}
    table = read_host_file(file).get(section, {})
    if not isinstance(table, dict):
        raise SettingsError(f"[{section}] in {file} must be a table")
    data.update(table)
    prefix = f"MEDGEST_{section.upper()}__"
    for name, value in (os.environ if env is None else env).items():
        if name.startswith(prefix):
            data[name[len(prefix) :].lower()] = _parse_value(value)
    for item in overrides or []:
        if "=" not in item:
            raise SettingsError(f"--set {item!r}: expected FIELD=VALUE")
        k, v = item.split("=", 1)
        data[k.strip()] = _parse_value(v)
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise SettingsError(describe_error(model, exc, section)) from None
