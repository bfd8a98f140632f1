"""Settings of the motion arbiter (``[motion]`` table, MEDGEST_MOTION__*, --set)."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from services.motion.engine import EngineConfig
from services.motion.journal import state_dir
from services.motion.safety import SafetyConfig


class Settings(BaseModel):
    model_config = ConfigDict(extra="forbid")

    backend: Literal["pybullet", "naoqi", "record"] = Field(
        "pybullet", description="what drives the robot: pybullet (simulated Pepper), naoqi (real Pepper), record (file)"
    )
    journal: bool = Field(
        True, description="remember ended utterances on disk, so a restarted arbiter performs none of them again"
    )
    journal_dir: str = Field(
        "", description="folder of the journal (default: $MEDGEST_STATE_DIR or ~/.local/state/medgest)"
    )
    auto_activate: bool = Field(False, description="start active; otherwise nothing moves before an activate command")
    unknown_policy: Literal["sgen", "rest"] = Field("sgen", description="UNKNOWN labels play sgen's gesture or rest")
    join_timeout_s: float = Field(30.0, gt=0, description="a label waits this long for its trajectory, then is dropped")
    orphan_ttl_s: float = Field(60.0, gt=0, description="trajectories without a label are kept this long")
    overlap: Literal["queue", "preempt"] = Field(
        "queue", description="a new gesture waits (queue) or replaces the current one with a blend (preempt)"
    )
    blend_s: float = Field(0.4, gt=0, le=5, description="cross-fade time when one gesture replaces another")
    max_queue: int = Field(8, ge=1, description="gestures waiting at most; the oldest is dropped beyond")
    max_duration_s: float = Field(
        120.0, gt=0, description="a gesture longer than this after the safety stage is rejected"
    )
    max_lateness_s: float = Field(
        15.0,
        ge=0,
        allow_inf_nan=False,
        description="a gesture that would start more than this many seconds after its sentence was heard "
        "(the arbiter's own clock: the utterance's arrival, else its first label or trajectory) is "
        "dropped as stale, when joined or while queued (sentences said during a link cut are "
        "labelled only after it); 0: never",
    )
    heartbeat_timeout_s: float = Field(
        0.0,
        ge=0,
        description="> 0: deadman; while moving, some upstream message (label, trajectory, command) must arrive "
        "this often, else go to the safe pose",
    )
    watch_services: list[str] = Field(
        default_factory=list,
        description='services (e.g. ["asr", "gsd", "mimic", "sgen"]) whose liveliness the arbiter watches: '
        "once seen, losing one (crash, link cut past the lease) sends the robot to the safe pose until it is back",
    )
    stiffness_idle_s: float = Field(1.0, ge=0, description="stiffness goes off this long after the robot stops moving")
    control_hz: float = Field(50.0, gt=0, le=200, description="control loop rate (ALMotion runs at 50 Hz)")
    margin: float = Field(0.02, ge=0, le=0.2, description="rad kept clear of every joint limit")
    vel_scale: float = Field(0.9, gt=0, le=1, description="fraction of each joint's max velocity used")
    accel_per_s: float = Field(5.0, gt=0, description="max acceleration = max velocity * this (rad/s^2)")
    rt_priority: int = Field(
        0,
        ge=0,
        le=99,
        description="> 0: run the control loop thread at this SCHED_FIFO priority (Linux, needs CAP_SYS_NICE)",
    )
    state_hz: float = Field(5.0, gt=0, le=50, description="MotionState publication rate")
    watchdog_s: float = Field(
        0.3, gt=0, description="the control loop or backend silent this long during motion is a fault"
    )
    reconnect_s: float = Field(2.0, gt=0, description="retry a lost backend this often")
    connect_timeout_s: float = Field(3.0, gt=0, description="deadline of a backend connect")
    naoqi_url: str = Field("tcp://127.0.0.1:9559", description="NAOqi address of the robot (qi URL)")
    naoqi_call_timeout_s: float = Field(0.2, gt=0, description="deadline of each ALMotion call")
    naoqi_speed: float = Field(
        1.0, gt=0, le=1, description="fractionMaxSpeed of setAngles (commands are already limited)"
    )
    record_path: str = Field("motion-record.jsonl", description="file the record backend appends commands to")
    speech: Literal["off", "espeak", "utterance", "naoqi", "naoqi-animated"] = Field(
        "off",
        description="the robot says each sentence as its gesture starts, the gesture fitted to the speech: "
        "espeak (simulator, espeak-ng) | utterance (simulator, the sentence's own audio) | naoqi "
        "(ALTextToSpeech) | naoqi-animated (ALAnimatedSpeech, its own gestures off) | off",
    )

    def journal_path(self, robot: str) -> Path:
        return (Path(self.journal_dir) if self.journal_dir else state_dir()) / f"motion-{robot}.ended"

    def engine_config(self, robot: str) -> EngineConfig:
        return EngineConfig(
            robot=robot,
            unknown_policy=self.unknown_policy,
            join_timeout_s=self.join_timeout_s,
            orphan_ttl_s=self.orphan_ttl_s,
            overlap=self.overlap,
            blend_s=self.blend_s,
            max_queue=self.max_queue,
            max_duration_s=self.max_duration_s,
            max_lateness_s=self.max_lateness_s,
            heartbeat_timeout_s=self.heartbeat_timeout_s,
            stiffness_idle_s=self.stiffness_idle_s,
            dt=1.0 / self.control_hz,
            safety=SafetyConfig(margin=self.margin, vel_scale=self.vel_scale, accel_per_s=self.accel_per_s),
        )
