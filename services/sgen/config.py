"""Settings of the sgen service (one model, validated when built; style.md #3)."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

GENERATORS = ("embedded", "bvh-folder")


class Settings(BaseModel):
    """[sgen] table of a host file; MEDGEST_SGEN__<FIELD>; --set field=value."""

    model_config = ConfigDict(extra="forbid")

    generator: Literal["embedded", "bvh-folder"] = Field(
        "embedded",
        description="who makes the gesture: embedded (CPU, default) or bvh-folder (an external "
        "generator's BVH from the hand-off folder or the bus; see services/sgen/HANDOFF.md)",
    )
    seed: int | None = Field(
        None, description="seed of the embedded generator's variation (default: derived from the utterance id)"
    )
    rate_hz: float = Field(
        25.0, gt=0, le=50, description="frame rate of the published trajectories (at most the arbiter's 50 Hz)"
    )
    amplitude: float = Field(1.0, ge=0.0, le=1.5, description="embedded: scale of every stroke (0 = stay at rest)")
    max_cached_utterances: int = Field(64, ge=1, le=10000, description="utterances kept per robot awaiting their label")
    pending_label_s: float = Field(10.0, gt=0, description="how long a label that arrived before its utterance is kept")
    handoff_dir: Path = Field(
        Path("sgen-handoff"),
        description="bvh-folder: where requests (<id>.wav, <id>.json) are written and <id>.bvh is picked up",
    )
    write_requests: bool = Field(True, description="bvh-folder: write <id>.wav + <id>.json for the generator")
    keep_files: bool = Field(False, description="bvh-folder: keep request and BVH files after use (else delete)")
    bvh_timeout_s: float = Field(20.0, gt=0, description="bvh-folder: how long to wait for a sentence's BVH")
    bvh_bus: bool = Field(True, description="bvh-folder: also accept BVH text on medgest/<robot>/sgen/bvh/<id>")
    fallback_embedded: bool = Field(
        True, description="bvh-folder: on timeout or a bad BVH, publish the embedded gesture instead of nothing"
    )
    skeleton: str = Field(
        "auto", description="bvh-folder: skeleton table (auto, trinity, sg72, cmu, bandai, generic) or a .json table"
    )
    every: int | None = Field(
        None, ge=1, description="bvh-folder: keep every Nth BVH frame (the paper: 12 at 60 Hz) before fitting"
    )
    poll_s: float = Field(0.05, gt=0, le=5, description="bvh-folder: how often the hand-off folder is checked")
    state_period_s: float = Field(1.0, gt=0, description="how often the ServiceState is published")
