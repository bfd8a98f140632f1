"""Settings of the mimic service (one model, validated when built; style.md #3)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from common.joints import REST_POSE, SAFE_POSE
from services.mimic.filters import TrackOptions
from services.mimic.mapping import MapOptions


class Settings(BaseModel):
    """[mimic] table of a host file; MEDGEST_MIMIC__<FIELD>; --set field=value."""

    model_config = ConfigDict(extra="forbid")

    method: Literal["world-3d", "reference-2d"] = Field(
        "world-3d", description="mapping: world-3d (metric 3-D landmarks, default) or reference-2d"
    )
    keyframe_every: int = Field(12, ge=1, le=1000, description="keep every Nth frame (plus the last), the paper's 12")
    max_width: int = Field(640, ge=0, description="downscale camera frames wider than this before pose (0: never)")
    visibility_threshold: float = Field(
        0.5, ge=0.0, le=1.0, description="a landmark below this MediaPipe visibility counts as unseen"
    )
    frame_margin: float = Field(
        0.25, ge=0.0, le=10.0, description="landmarks further outside the picture than this fraction are unseen"
    )
    hold_s: float = Field(0.5, ge=0.0, description="an unseen joint holds its last angle this long...")
    relax_tau_s: float = Field(0.6, gt=0.0, description="...then relaxes to neutral with this time constant")
    speed_fraction: float = Field(
        0.9, gt=0.0, le=1.0, description="per-frame change limited to this fraction of each joint's max velocity"
    )
    smooth: bool = Field(True, description="One Euro smoothing of the measured angles")
    min_cutoff: float = Field(1.5, gt=0.0, description="One Euro minimum cutoff (Hz)")
    beta: float = Field(1.0, ge=0.0, description="One Euro speed coefficient")
    d_cutoff: float = Field(1.0, gt=0.0, description="One Euro derivative cutoff (Hz)")
    head_pitch_offset: float = Field(
        0.14, ge=-0.5, le=0.5, description="pitch (rad, down) of the nose-ear line when looking straight ahead"
    )
    lean_gain: float = Field(1.0, ge=0.0, le=2.0, description="scale from torso lean to HipRoll/HipPitch")
    neutral: Literal["rest", "safe"] = Field(
        "rest", description="pose to relax to and to hold without a person: rest (REST_POSE) or safe (SAFE_POSE)"
    )
    buffer_s: float = Field(60.0, gt=0.0, description="seconds of mapped frames kept in the ring buffer")
    wait_for_frames_s: float = Field(
        1.5, ge=0.0, description="when a label comes before the frames up to t1, wait at most this long for them"
    )
    frame_slack_s: float = Field(
        0.05, ge=0.0, description="frames up to t1 minus this count as 'reached t1' (about one frame period)"
    )
    frame_jump_s: float = Field(
        10.0, gt=0.0, description="a frame more than this after the latest one (or not after it) is rejected"
    )
    reanchor_frames: int = Field(
        15, ge=2, description="this many rejected frames in a row that agree with one another start a new timeline"
    )
    state_period_s: float = Field(1.0, gt=0, description="how often the ServiceState is published")

    def neutral_pose(self) -> np.ndarray:
        return np.array(REST_POSE if self.neutral == "rest" else SAFE_POSE, dtype=float)

    def map_options(self) -> MapOptions:
        return MapOptions(
            visibility_threshold=self.visibility_threshold,
            frame_margin=self.frame_margin,
            head_pitch_offset=self.head_pitch_offset,
            lean_gain=self.lean_gain,
        )

    def track_options(self) -> TrackOptions:
        return TrackOptions(
            min_cutoff=self.min_cutoff,
            beta=self.beta,
            d_cutoff=self.d_cutoff,
            hold_s=self.hold_s,
            relax_tau_s=self.relax_tau_s,
            speed_fraction=self.speed_fraction,
            smooth=self.smooth,
        )
