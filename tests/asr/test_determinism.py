"""The same audio, the same words: an offline transcript is a function of the audio
alone, and the live path a function of the audio and its chunks, however fast the
speculative worker is (slow: real Whisper tiny.en)."""

from __future__ import annotations

import threading
import time

import pytest

from services.asr.config import Settings
from services.asr.offline import build_core, run_samples, transcribe_file
from services.asr.transcriber import WhisperTranscriber

pytestmark = pytest.mark.slow
T0 = 1_765_700_000.0


class SlowSpeculation:
    """A transcriber whose speculative passes (on the worker thread) take 0.4 s longer:
    a busier CPU, so pauses are deferred and ends come before their speculation."""

    def __init__(self, tr: WhisperTranscriber):
        self.tr = tr
        self.slowed = 0

    def __getattr__(self, name: str):
        return getattr(self.tr, name)

    def transcribe(self, clip, offset, prompt=None):
        if threading.current_thread().name.startswith("asr-spec"):
            self.slowed += 1
            time.sleep(0.4)
        return self.tr.transcribe(clip, offset, prompt)


def heard(core, samples, chunk_ms: int = 100) -> list[tuple[str, float, float]]:
    try:
        return [(h.text, round(h.t0, 4), round(h.t1, 4)) for h in run_samples(core, samples, chunk_ms, start=T0)]
    finally:
        core.close()


def test_an_offline_transcript_is_the_same_on_every_run(clinic_speech):
    settings = Settings(model="tiny.en")
    runs = [transcribe_file(clinic_speech.path, settings)["sentences"] for _ in range(3)]  # a fresh model each
    assert len(runs[0]) == 5 and runs[1] == runs[0] and runs[2] == runs[0]


def test_the_live_path_gives_the_same_sentences_whatever_the_speculative_worker_takes(tiny_fast, clinic_speech) -> None:
    settings = Settings(model="tiny.en")
    fast = heard(build_core(settings, speculate=True, transcriber=tiny_fast), clinic_speech.samples)
    slow_tr = SlowSpeculation(tiny_fast)
    slow_core = build_core(settings, speculate=True, transcriber=slow_tr)  # type: ignore[arg-type]
    slow = heard(slow_core, clinic_speech.samples)
    again = heard(build_core(settings, speculate=True, transcriber=tiny_fast), clinic_speech.samples)
    assert len(fast) == 5 and slow == fast and again == fast
    assert slow_tr.slowed > 0 and slow_core.stats.speculations_used < 5  # the slow run did go another way
