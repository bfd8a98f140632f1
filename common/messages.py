"""Message models: the contract every service speaks (docs/architecture.md).

Every message carries ``schema_version``, the ``robot`` id and a ``stamp`` (Unix
seconds when it was made); the ones about a sentence carry its ``utterance_id``.
Times that refer to media (``t0``, ``t1``, a frame's ``t``) are Unix seconds on the
capture host's clock, the same clock for audio and camera. Arrays are numpy and
travel as typed binary (common.codec). Validation rejects NaN/inf, wrong shapes
and wrong dtypes, so a decoded message is always safe to use.
"""

from __future__ import annotations

import time
from enum import Enum
from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from common.joints import JOINT_NAMES, N_JOINTS

SCHEMA_VERSION = 1
RobotId = Annotated[str, Field(pattern=r"^[A-Za-z0-9_\-]{1,64}$")]

# Bounds every decoded message is held to, so that one valid-looking but absurd message
# cannot stall a service (a 10^5 s utterance, a 400k-frame trajectory, 1 Hz audio).
MIN_SAMPLE_RATE, MAX_SAMPLE_RATE = 8_000, 48_000  #: Hz, audio chunks and utterances
MAX_CHUNK_S = 10.0  #: one audio chunk
MAX_UTTERANCE_S = 120.0  #: t1 - t0 of an utterance or label: no spoken sentence is longer
MAX_TRAJECTORY_FRAMES = 6_000  #: 2 minutes at the 50 Hz control rate (the arbiter plans every frame)
MAX_TRAJECTORY_S = 180.0  #: the last frame's time


def now() -> float:
    return time.time()


class Message(BaseModel):
    """Base of every bus message."""

    model_config = ConfigDict(arbitrary_types_allowed=True, extra="forbid", frozen=True)
    #: message type name used on the wire; each subclass sets it
    TYPE: ClassVar[str] = "Message"

    schema_version: int = SCHEMA_VERSION
    robot: RobotId
    stamp: float = Field(default_factory=now)

    @field_validator("schema_version")
    @classmethod
    def _known_version(cls, v: int) -> int:
        if v != SCHEMA_VERSION:
            raise ValueError(f"unknown schema version {v} (this build speaks {SCHEMA_VERSION})")
        return v

    @field_validator("stamp")
    @classmethod
    def _finite_stamp(cls, v: float) -> float:
        if not np.isfinite(v):
            raise ValueError("stamp must be finite")
        return v


def _finite(name: str, v: float) -> float:
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def _span(t0: float, t1: float) -> None:
    """A media span: finite, ordered, no longer than MAX_UTTERANCE_S."""
    if not (np.isfinite(t0) and np.isfinite(t1)) or t1 < t0:
        raise ValueError(f"need finite t0 <= t1, got t0={t0} t1={t1}")
    if t1 - t0 > MAX_UTTERANCE_S:
        raise ValueError(f"t1 - t0 = {t1 - t0:.1f} s is over the {MAX_UTTERANCE_S:.0f} s an utterance may last")


def _array(v: Any, dtype: Any, ndim: int, name: str) -> np.ndarray:
    a = np.asarray(v)
    if a.ndim != ndim:
        raise ValueError(f"{name} must have {ndim} dimension(s), got shape {a.shape}")
    if a.dtype.kind not in np.dtype(dtype).kind and not (a.dtype.kind in "iu" and np.dtype(dtype).kind == "f"):
        raise ValueError(f"{name} must be {np.dtype(dtype)}, got {a.dtype}")
    a = a.astype(dtype, copy=False)
    if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains NaN or inf")
    return a


class AudioChunk(Message):
    """A block of mono PCM from a microphone bridge."""

    TYPE: ClassVar[str] = "AudioChunk"
    seq: int = Field(ge=0)
    t0: float  #: capture time of the first sample
    sample_rate: int = Field(ge=MIN_SAMPLE_RATE, le=MAX_SAMPLE_RATE)
    samples: np.ndarray  #: int16 (preferred) or float32 in [-1, 1]
    source: str = "mic"

    @field_validator("t0")
    @classmethod
    def _t0(cls, v: float) -> float:
        return _finite("t0", v)

    @model_validator(mode="after")
    def _length(self) -> AudioChunk:
        if len(self.samples) > MAX_CHUNK_S * self.sample_rate:
            raise ValueError(
                f"a chunk holds at most {MAX_CHUNK_S:.0f} s, got {len(self.samples) / self.sample_rate:.1f} s"
            )
        return self

    @field_validator("samples", mode="before")
    @classmethod
    def _samples(cls, v: Any) -> np.ndarray:
        a = np.asarray(v)
        if a.ndim != 1 or a.size == 0:
            raise ValueError(f"samples must be a non-empty 1-D array, got shape {a.shape}")
        if a.dtype == np.int16:
            return a
        if a.dtype.kind != "f":
            raise ValueError(f"samples must be int16 or float32, got {a.dtype}")
        a = a.astype(np.float32, copy=False)
        if not np.all(np.isfinite(a)):
            raise ValueError("samples contain NaN or inf")
        if np.max(np.abs(a)) > 1.0 + 1e-6:
            raise ValueError("float samples must lie in [-1, 1]")
        return a

    def as_float(self) -> np.ndarray:
        if self.samples.dtype == np.int16:
            return self.samples.astype(np.float32) / 32768.0
        return self.samples

    @property
    def t1(self) -> float:
        return self.t0 + len(self.samples) / self.sample_rate


class CameraFrame(Message):
    """One RGB image from a camera bridge."""

    TYPE: ClassVar[str] = "CameraFrame"
    seq: int = Field(ge=0)
    t: float  #: capture time
    image: np.ndarray  #: uint8, (height, width, 3), RGB
    source: str = "camera"

    @field_validator("t")
    @classmethod
    def _t(cls, v: float) -> float:
        return _finite("t", v)

    @field_validator("image", mode="before")
    @classmethod
    def _image(cls, v: Any) -> np.ndarray:
        a = np.asarray(v)
        if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] != 3 or min(a.shape[:2]) < 8:
            raise ValueError(f"image must be uint8 (h, w, 3) with h, w >= 8, got {a.dtype} {a.shape}")
        return a


class Utterance(Message):
    """One sentence heard by ASR, with its audio so sgen needs no second fetch."""

    TYPE: ClassVar[str] = "Utterance"
    utterance_id: str = Field(min_length=1, max_length=128)
    seq: int = Field(ge=0)  #: 0, 1, 2... per ASR run, so gaps are visible
    text: str = Field(min_length=1, max_length=4000)
    t0: float
    t1: float
    language: str = "en"
    confidence: float = Field(ge=0.0, le=1.0)
    sample_rate: int = Field(default=16000, ge=MIN_SAMPLE_RATE, le=MAX_SAMPLE_RATE)
    audio: np.ndarray = Field(default_factory=lambda: np.zeros(0, np.int16))  #: int16 mono of [t0, t1]
    model: str = ""

    @field_validator("audio", mode="before")
    @classmethod
    def _audio(cls, v: Any) -> np.ndarray:
        a = np.asarray(v)
        if a.ndim != 1 or a.dtype != np.int16:
            raise ValueError(f"audio must be 1-D int16, got {a.dtype} {a.shape}")
        return a

    @model_validator(mode="after")
    def _ordered(self) -> Utterance:
        _span(self.t0, self.t1)
        if len(self.audio) > (MAX_UTTERANCE_S + 1) * self.sample_rate:
            raise ValueError(f"audio of {len(self.audio) / self.sample_rate:.1f} s is over {MAX_UTTERANCE_S:.0f} s")
        return self


class SpeechAct(str, Enum):
    CONSENT = "CONSENT"
    INSTRUCTION = "INSTRUCTION"
    NEITHER = "NEITHER"
    UNKNOWN = "UNKNOWN"


class Label(Message):
    """The speech act of one utterance, with who decided and how sure it was."""

    TYPE: ClassVar[str] = "Label"
    utterance_id: str = Field(min_length=1, max_length=128)
    label: SpeechAct
    confidence: float = Field(ge=0.0, le=1.0)
    backend: str
    model: str = ""
    latency_ms: float = Field(ge=0.0)
    #: copied from the utterance so mimic can cut its window without a second lookup
    t0: float
    t1: float
    text: str = ""
    utterance_stamp: float = 0.0  #: when ASR published the utterance
    reason: str = Field("", max_length=200)  #: why UNKNOWN, or a note on the input (a truncation)

    @model_validator(mode="after")
    def _ordered(self) -> Label:
        _span(self.t0, self.t1)
        return self


class Trajectory(Message):
    """A joint trajectory for one utterance: n x 12 angles at increasing times."""

    TYPE: ClassVar[str] = "Trajectory"
    utterance_id: str = Field(min_length=1, max_length=128)
    source: Literal["mimic", "sgen", "rest", "command"]
    times: np.ndarray  #: (n,) seconds from the start of the gesture, increasing
    angles: np.ndarray  #: (n, 12) radians, common.joints order
    joint_names: tuple[str, ...] = JOINT_NAMES
    info: dict[str, Any] = Field(default_factory=dict)  #: method, options, fidelity...

    @field_validator("times", mode="before")
    @classmethod
    def _times(cls, v: Any) -> np.ndarray:
        return _array(v, np.float64, 1, "times")

    @field_validator("angles", mode="before")
    @classmethod
    def _angles(cls, v: Any) -> np.ndarray:
        return _array(v, np.float64, 2, "angles")

    @model_validator(mode="after")
    def _shape(self) -> Trajectory:
        if tuple(self.joint_names) != JOINT_NAMES:
            raise ValueError(f"joint_names must be {list(JOINT_NAMES)}")
        n = len(self.times)
        if n == 0:
            raise ValueError("a trajectory needs at least one frame")
        if n > MAX_TRAJECTORY_FRAMES:
            raise ValueError(f"a trajectory holds at most {MAX_TRAJECTORY_FRAMES} frames, got {n}")
        if self.times[0] < 0 or self.times[-1] > MAX_TRAJECTORY_S:
            raise ValueError(
                f"frame times must lie in [0, {MAX_TRAJECTORY_S:.0f}] s, got {self.times[0]}..{self.times[-1]}"
            )
        if self.angles.shape != (n, N_JOINTS):
            raise ValueError(f"angles must be ({n}, {N_JOINTS}), got {self.angles.shape}")
        if n > 1 and not np.all(np.diff(self.times) > 0):
            raise ValueError("times must strictly increase")
        return self


class Outcome(Message):
    """How one utterance ended: executed on the robot or dropped, and why."""

    TYPE: ClassVar[str] = "Outcome"
    utterance_id: str
    status: Literal["executed", "dropped"]
    reason: str = ""
    label: SpeechAct | None = None
    source: Literal["mimic", "sgen", "rest"] | None = None
    latency_ms: float | None = None  #: utterance published -> motion started
    duration_s: float = 0.0
    speech_start: float | None = None  #: unix s the robot began saying the sentence (None: it did not speak)
    gesture_start: float | None = None  #: unix s the gesture's first frame was reached, when it spoke
    speech_offset_ms: float | None = None  #: speech_start - gesture_start


class MotionCommand(Message):
    """Operator command to the arbiter."""

    TYPE: ClassVar[str] = "MotionCommand"
    command: Literal["activate", "deactivate", "estop", "release"]
    reason: str = ""


class MotionState(Message):
    """The arbiter's state, published periodically and after each change."""

    TYPE: ClassVar[str] = "MotionState"
    active: bool
    estop: bool
    backend: str
    pose: np.ndarray  #: (12,) last commanded angles
    executing: str | None = None
    queued: list[str] = Field(default_factory=list)
    counters: dict[str, int] = Field(default_factory=dict)
    last_outcomes: list[Outcome] = Field(default_factory=list)

    @field_validator("pose", mode="before")
    @classmethod
    def _pose(cls, v: Any) -> np.ndarray:
        a = _array(v, np.float64, 1, "pose")
        if a.shape != (N_JOINTS,):
            raise ValueError(f"pose must have {N_JOINTS} angles, got {a.shape}")
        return a


class ServiceState(Message):
    """Health of one service: its counters (received, published, rejected...)."""

    TYPE: ClassVar[str] = "ServiceState"
    service: str
    counters: dict[str, int] = Field(default_factory=dict)
    last_reject: str = ""
    info: dict[str, Any] = Field(default_factory=dict)


MESSAGE_TYPES: dict[str, type[Message]] = {
    m.TYPE: m
    for m in (AudioChunk, CameraFrame, Utterance, Label, Trajectory, Outcome, MotionCommand, MotionState, ServiceState)
}
