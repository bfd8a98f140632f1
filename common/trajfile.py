"""The trajectory file every command reads and writes:
``{"joint_names": [12 names], "times": [s, ...], "angles": [[12 floats], ...]}``
(times in seconds from the start of the clip; extra keys, e.g. "info", are kept).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from common.joints import JOINT_NAMES, N_JOINTS


class TrajectoryFileError(ValueError):
    """A trajectory file that cannot be used, with a one-line reason."""


@dataclass
class TrajectoryData:
    times: np.ndarray  #: (n,)
    angles: np.ndarray  #: (n, 12)
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        return float(self.times[-1] - self.times[0]) if len(self.times) else 0.0


def to_json_dict(times: np.ndarray, angles: np.ndarray, info: dict[str, Any] | None = None) -> dict[str, Any]:
    d: dict[str, Any] = {
        "joint_names": list(JOINT_NAMES),
        "times": [round(float(t), 6) for t in times],
        "angles": [[round(float(a), 6) for a in row] for row in np.asarray(angles)],
    }
    if info:
        d["info"] = info
    return d


def save(path: str | Path, times: np.ndarray, angles: np.ndarray, info: dict[str, Any] | None = None) -> None:
    Path(path).write_text(json.dumps(to_json_dict(times, angles, info)))


def parse(obj: Any, strict: bool = True) -> TrajectoryData:
    """Validate a decoded JSON object. ``strict=False`` keeps NaN/inf and
    non-increasing times (for a safety stage that repairs and reports them)."""
    if not isinstance(obj, dict):
        raise TrajectoryFileError("top level must be an object with joint_names, times, angles")
    for k in ("joint_names", "times", "angles"):
        if k not in obj:
            raise TrajectoryFileError(f"missing key {k!r}")
    names = obj["joint_names"]
    if not isinstance(names, list) or len(names) != N_JOINTS:
        raise TrajectoryFileError(f"joint_names must list the {N_JOINTS} joints {', '.join(JOINT_NAMES)}")
    if list(names) != list(JOINT_NAMES):
        if sorted(map(str, names)) != sorted(JOINT_NAMES):
            unknown = sorted(set(map(str, names)) - set(JOINT_NAMES))
            raise TrajectoryFileError(f"unknown joint names {unknown}; expected {', '.join(JOINT_NAMES)}")
    times_raw, angles_raw = obj["times"], obj["angles"]
    if not isinstance(times_raw, list) or not isinstance(angles_raw, list):
        raise TrajectoryFileError("times and angles must be lists")
    if len(times_raw) == 0:
        raise TrajectoryFileError("a trajectory needs at least one frame")
    if len(times_raw) != len(angles_raw):
        raise TrajectoryFileError(f"{len(times_raw)} times but {len(angles_raw)} rows of angles")
    try:
        times = np.array([_num(t) for t in times_raw], dtype=float)
        rows = []
        for i, row in enumerate(angles_raw):
            if not isinstance(row, list) or len(row) != N_JOINTS:
                raise TrajectoryFileError(f"angles row {i} must have {N_JOINTS} numbers")
            rows.append([_num(a) for a in row])
        angles = np.array(rows, dtype=float).reshape(len(rows), N_JOINTS)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, TrajectoryFileError):
            raise
        raise TrajectoryFileError(f"non-numeric value: {exc}") from None
    if list(names) != list(JOINT_NAMES):  # reorder into the canonical order
        order = [list(names).index(n) for n in JOINT_NAMES]
        angles = angles[:, order]
    if strict:
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(angles))):
            raise TrajectoryFileError("times or angles contain NaN or inf")
        if len(times) > 1 and not np.all(np.diff(times) > 0):
            i = int(np.argmin(np.diff(times) > 0))
            raise TrajectoryFileError(f"times must strictly increase (frame {i + 1}: {times[i + 1]} after {times[i]})")
    raw_info = obj.get("info")
    info: dict[str, Any] = raw_info if isinstance(raw_info, dict) else {}
    return TrajectoryData(times, angles, info)


def _num(v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        if v is None:
            return math.nan
        raise TypeError(f"{v!r} is not a number")
    return float(v)


def load(path: str | Path, strict: bool = True) -> TrajectoryData:
    p = Path(path)
    try:
        text = p.read_text()
    except FileNotFoundError:
        raise TrajectoryFileError(f"{p}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise TrajectoryFileError(f"{p}: cannot read: {exc}") from None
    try:
        obj = json.loads(text)  # Python's json accepts NaN / Infinity literals
    except json.JSONDecodeError as exc:
        raise TrajectoryFileError(f"{p}: not JSON: {exc}") from None
    try:
        return parse(obj, strict=strict)
    except TrajectoryFileError as exc:
        raise TrajectoryFileError(f"{p}: {exc}") from None
