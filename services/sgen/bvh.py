"""BVH reading and forward kinematics (pure numpy, no zenoh).

``parse_bvh(text)`` returns a :class:`Motion`: the joint hierarchy (offsets,
channels in the order the file declares them) and the frames. ``Motion.fk()``
composes every joint's rotations, per channel in the declared Euler order
(``Zrotation Xrotation Yrotation`` means R = Rz @ Rx @ Ry, the BVH convention),
down the hierarchy to world-space rotations and positions for all frames at once.
Position channels on a non-root joint replace its offset (Bandai writes them).
Anything malformed raises :class:`BVHError` with a one-line reason.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)

_ROT = {"Xrotation": 0, "Yrotation": 1, "Zrotation": 2}
_POS = {"Xposition": 0, "Yposition": 1, "Zposition": 2}
MAX_FRAMES = 1_000_000


class BVHError(ValueError):
    """A BVH that cannot be used, with a one-line reason."""


@dataclass
class Joint:
    name: str
    parent: int  #: index of the parent joint, -1 for the root
    offset: np.ndarray  #: (3,) in the parent's frame
    channels: list[str]
    first_channel: int  #: column of this joint's first channel in a frame row
    end_site: np.ndarray | None = None  #: offset of an End Site child, if any


@dataclass
class Motion:
    joints: list[Joint]
    frames: np.ndarray  #: (n_frames, n_channels) as in the file (degrees, units)
    frame_time: float
    index: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.index = {j.name: i for i, j in enumerate(self.joints)}

    @property
    def n_frames(self) -> int:
        return int(self.frames.shape[0])

    @property
    def fps(self) -> float:
        return 1.0 / self.frame_time

    @property
    def duration(self) -> float:
        return self.n_frames * self.frame_time

    def fk(self, frames: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """World rotations (F, J, 3, 3) and positions (F, J, 3) of every joint.

        ``frames`` defaults to the file's frames; pass zeros to get the skeleton's
        zero-rotation pose."""
        data = self.frames if frames is None else np.atleast_2d(frames)
        n = data.shape[0]
        nj = len(self.joints)
        rots = np.empty((n, nj, 3, 3))
        pos = np.empty((n, nj, 3))
        for j, joint in enumerate(self.joints):
            local_r = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
            trans = np.broadcast_to(joint.offset, (n, 3)).copy()
            for k, ch in enumerate(joint.channels):
                col = data[:, joint.first_channel + k]
                if ch in _ROT:
                    local_r = local_r @ _axis_rot(_ROT[ch], np.radians(col))
                elif joint.parent >= 0:  # a root's translation does not change directions
                    trans[:, _POS[ch]] = col
            if joint.parent < 0:
                rots[:, j] = local_r
                pos[:, j] = trans
            else:
                pr = rots[:, joint.parent]
                rots[:, j] = pr @ local_r
                pos[:, j] = pos[:, joint.parent] + np.einsum("fij,fj->fi", pr, trans)
        return rots, pos

    def zero_frame(self) -> np.ndarray:
        """A frame row with every rotation 0 and positions at the offsets."""
        row = np.zeros(self.frames.shape[1])
        for joint in self.joints:
            for k, ch in enumerate(joint.channels):
                if ch in _POS:
                    row[joint.first_channel + k] = joint.offset[_POS[ch]]
        return row


def _axis_rot(axis: int, a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    m = np.zeros(a.shape + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]  # the plane the rotation acts in
    m[..., axis, axis] = 1.0
    m[..., i, i] = c
    m[..., j, j] = c
    m[..., i, j] = -s
    m[..., j, i] = s
    return m


def _floats(tokens: list[str], where: str) -> np.ndarray:
    try:
        v = np.array([float(t) for t in tokens])
    except ValueError:
        raise BVHError(f"{where}: expected numbers, got {' '.join(tokens)[:60]!r}") from None
    if not np.all(np.isfinite(v)):
        raise BVHError(f"{where}: NaN or inf")
    return v


def parse_bvh(text: str) -> Motion:
    """Parse BVH text into a :class:`Motion` (raises BVHError)."""
    lines = text.splitlines()
    if not lines or lines[0].strip().upper() != "HIERARCHY":
        raise BVHError("not a BVH file: first line must be HIERARCHY")
    joints: list[Joint] = []
    stack: list[int] = []  # joint index per open brace; -2 marks an End Site
    pending: tuple[str, int] | None = None  # (name, parent) of a joint awaiting its "{"
    n_channels = 0
    i = 1
    while i < len(lines):
        tok = lines[i].split()
        i += 1
        if not tok:
            continue
        head = tok[0].upper()
        where = f"line {i}"
        if head in ("ROOT", "JOINT"):
            if len(tok) < 2:
                raise BVHError(f"{where}: {tok[0]} without a name")
            if head == "ROOT" and (stack or joints):
                raise BVHError(f"{where}: more than one ROOT is not supported")
            if head == "JOINT" and (not stack or stack[-1] < 0):
                raise BVHError(f"{where}: JOINT outside a joint")
            pending = (" ".join(tok[1:]), stack[-1] if stack else -1)
        elif head == "END":
            if not stack or stack[-1] < 0:
                raise BVHError(f"{where}: End Site outside a joint")
            pending = ("", -2)
        elif head == "{":
            if pending is None:
                raise BVHError(f"{where}: unexpected '{{'")
            name, parent = pending
            pending = None
            if parent == -2:
                stack.append(-2 - stack[-1])  # remember the owner: -2 - index
                continue
            if name in (j.name for j in joints):
                raise BVHError(f"{where}: duplicate joint name {name!r}")
            joints.append(Joint(name, parent, np.zeros(3), [], n_channels))
            stack.append(len(joints) - 1)
        elif head == "}":
            if not stack:
                raise BVHError(f"{where}: unbalanced '}}'")
            stack.pop()
        elif head == "OFFSET":
            if not stack:
                raise BVHError(f"{where}: OFFSET outside a joint")
            v = _floats(tok[1:4], where)
            if len(v) != 3:
                raise BVHError(f"{where}: OFFSET needs 3 numbers")
            if stack[-1] <= -2:
                joints[-2 - stack[-1]].end_site = v
            else:
                joints[stack[-1]].offset = v
        elif head == "CHANNELS":
            if not stack or stack[-1] < 0:
                raise BVHError(f"{where}: CHANNELS outside a joint")
            try:
                count = int(tok[1])
            except (IndexError, ValueError):
                raise BVHError(f"{where}: CHANNELS needs a count") from None
            chans = tok[2:]
            if len(chans) != count:
                raise BVHError(f"{where}: CHANNELS says {count} but lists {len(chans)}")
            bad = [c for c in chans if c not in _ROT and c not in _POS]
            if bad:
                raise BVHError(f"{where}: unknown channel {bad[0]!r}")
            j = joints[stack[-1]]
            j.channels, j.first_channel = chans, n_channels
            n_channels += count
        elif head == "MOTION":
            break
        else:
            raise BVHError(f"{where}: unexpected {tok[0]!r} in HIERARCHY")
    else:
        raise BVHError("no MOTION section")
    if stack or not joints:
        raise BVHError("HIERARCHY is incomplete (unbalanced braces or no joints)")
    n_frames, frame_time = None, None
    while i < len(lines) and (n_frames is None or frame_time is None):
        line = lines[i].strip()
        i += 1
        if not line:
            continue
        key, _, value = line.partition(":")
        try:
            if key.strip().lower() == "frames":
                n_frames = int(value)
            elif key.strip().lower() == "frame time":
                frame_time = float(value)
            else:
                raise BVHError(f"line {i}: expected 'Frames:' and 'Frame Time:'")
        except ValueError:
            raise BVHError(f"line {i}: bad number in {line[:40]!r}") from None
    if n_frames is None or frame_time is None:
        raise BVHError("MOTION needs 'Frames:' and 'Frame Time:'")
    if not (0 < n_frames <= MAX_FRAMES):
        raise BVHError(f"Frames: {n_frames} out of range (1..{MAX_FRAMES})")
    if not (np.isfinite(frame_time) and 1e-4 <= frame_time <= 10.0):
        raise BVHError(f"Frame Time: {frame_time} out of range (0.0001..10 s)")
    rows = [ln for ln in lines[i:] if ln.strip()]
    if len(rows) < n_frames:
        raise BVHError(f"Frames: {n_frames} but only {len(rows)} rows of motion")
    if len(rows) > n_frames:
        log.warning("BVH has %d motion rows, Frames says %d: using the first %d", len(rows), n_frames, n_frames)
    try:
        frames = np.array([r.split() for r in rows[:n_frames]], dtype=float)
    except ValueError:
        counts = {len(r.split()) for r in rows[:n_frames]}
        if len(counts) > 1:
            raise BVHError(f"motion rows have different lengths {sorted(counts)[:4]}; need {n_channels}") from None
        raise BVHError("motion rows contain non-numbers") from None
    if frames.ndim != 2 or frames.shape[1] != n_channels:
        got = frames.shape[1] if frames.ndim == 2 else "?"
        raise BVHError(f"motion rows have {got} values, the hierarchy declares {n_channels} channels")
    if not np.all(np.isfinite(frames)):
        raise BVHError("motion contains NaN or inf")
    return Motion(joints, frames, frame_time)


def read_bvh(path: str | Path) -> Motion:
    """Read and parse a BVH file (raises BVHError for missing/unreadable files too)."""
    p = Path(path)
    try:
        text = p.read_text(errors="strict")
    except FileNotFoundError:
        raise BVHError(f"{p}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise BVHError(f"{p}: cannot read: {exc}") from None
    try:
        return parse_bvh(text)
    except BVHError as exc:
        raise BVHError(f"{p}: {exc}") from None
