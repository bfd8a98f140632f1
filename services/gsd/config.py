"""Settings of the gsd service (one model, validated when built; style.md #3)."""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, field_validator

from services.gsd import BACKENDS
from services.gsd.model import DEFAULT_BUNDLE


class Settings(BaseModel):
    """[gsd] table of a host file; MEDGEST_GSD__<FIELD>; --set field=value."""

    model_config = ConfigDict(extra="forbid")

    backend: str = Field("embedded", description="which classifier decides: embedded (CPU, default), ollama, cascade")
    all_robots: bool = Field(False, description="subscribe to the utterances of every robot (medgest/*/asr/utterance)")
    model_path: Path = Field(
        DEFAULT_BUNDLE,
        description="folder of the embedded classifier (classifier.onnx + model.json, written by medgest gsd train)",
    )
    onnx_threads: int = Field(2, ge=1, le=64, description="onnxruntime intra-op threads for the classifier")
    unknown_below: float = Field(
        0.0,
        ge=0.0,
        lt=1.0,
        description="embedded: a calibrated confidence under this gives UNKNOWN (the "
        "arbiter's default path); 0 keeps every answer, which scores best when no LLM is there to ask",
    )
    context_max_gap_s: float = Field(
        30.0,
        ge=0.0,
        description="the robot's previous sentence is the context when it ended at most this "
        "long before the next began",
    )
    ollama_host: str | None = Field(
        None, description="Ollama server URL (default: the OLLAMA_HOST variable, else http://127.0.0.1:11434)"
    )
    ollama_allow: list[str] = Field(
        default_factory=list,
        description="site hosts the sentence text may be sent to over plain HTTP (names, addresses or networks "
        "such as 10.0.0.0/24); loopback is always allowed, https to a named host too, anything else refuses to start",
    )
    ollama_model: str = Field("qwen3:8b", description="Ollama model used by the ollama and cascade backends")
    ollama_timeout_s: float = Field(30.0, gt=0, description="per-request timeout for the Ollama server")
    ollama_retries: int = Field(2, ge=0, le=10, description="extra attempts after a failed Ollama request")
    ollama_think: bool = Field(False, description="let reasoning models think (the paper turns it off)")
    cascade_threshold: float = Field(
        0.75, ge=0.0, le=1.0, description="cascade: ask the LLM when the embedded confidence is below this"
    )
    cascade_recheck_s: float = Field(
        30.0, gt=0, description="cascade: after the LLM failed, wait this long before trying it again"
    )
    queue_size: int = Field(
        64, ge=1, le=10_000, description="utterances waiting to be labelled before new ones are rejected"
    )
    state_period_s: float = Field(1.0, gt=0, description="how often the ServiceState is published")

    @field_validator("backend")
    @classmethod
    def _known_backend(cls, v: str) -> str:
        if v not in BACKENDS:
            raise ValueError(f"accepted: {', '.join(BACKENDS)}")
        return v
