"""The streaming core with a scripted transcriber and a level VAD (no model, deterministic):
politeness tails, the early end, deferred speculation."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from services.asr.sentences import Word
from services.asr.stream import StreamingASR, StreamOptions
from services.asr.transcriber import Transcript
from services.asr.vad import WINDOW

R = 16000


class LevelVad:
    """Speech wherever the window is loud (the scripted audio is a tone or zeros)."""

    name = "level"

    def probs(self, windows: np.ndarray) -> np.ndarray:
        w = np.asarray(windows, np.float32).reshape(-1, WINDOW)
        return np.where(np.sqrt(np.mean(w**2, axis=1)) > 0.01, 0.9, 0.0)

    def reset(self) -> None:
        pass


class ScriptedTranscriber:
    """Returns the scripted words whose start lies inside the clip, as Whisper would."""

    model_name = "scripted"

    def __init__(self, script: list[tuple[str, float, float]], gate: threading.Event | None = None):
        self.words = [Word(" " + t, int(a * R), int(b * R), 0.9) for t, a, b in script]
        self.calls: list[tuple[int, int]] = []
        self.gate = gate

    def transcribe(self, clip: np.ndarray, offset: int, prompt: str | None = None) -> Transcript:
        if self.gate is not None and not self.calls:
            assert self.gate.wait(10)
        self.calls.append((offset, offset + len(clip)))
        words = [w for w in self.words if offset <= w.start < offset + len(clip)]
        return Transcript(words, "en", 0.0)


def words_at(text: str, start: float, dur: float = 0.25, gap: float = 0.05) -> list[tuple[str, float, float]]:
    out, t = [], start
    for w in text.split():
        out.append((w, t, t + dur))
        t += dur + gap
    return out


def audio_for(script, total_s: float) -> np.ndarray:
    x = np.zeros(int(total_s * R), np.float32)
    for _, a, b in script:
        n = int(b * R) - int(a * R)
        x[int(a * R) : int(b * R)] = 0.3 * np.sin(2 * np.pi * 200 * np.arange(n) / R)
    # words of one phrase are 50 ms apart: bridge those gaps as one voice would
    for (_, _, b0), (_, a1, _) in zip(script, script[1:]):
        if a1 - b0 <= 0.06:
            n = int(a1 * R) - int(b0 * R)
            x[int(b0 * R) : int(a1 * R)] = 0.3 * np.sin(2 * np.pi * 200 * np.arange(n) / R)
    return x


def run(script, total_s: float, chunk: int = 512, **opts):
    """Feed chunk by chunk; returns [(sentence, audio seconds fed when it came out)], core."""
    opts.setdefault("speculate", False)
    tr = ScriptedTranscriber(script, opts.pop("gate", None))
    core = StreamingASR(tr, LevelVad(), StreamOptions(**opts))
    x = audio_for(script, total_s)
    out = []
    for i in range(0, len(x), chunk):
        out += [(h, (i + chunk) / R) for h in core.feed(x[i : i + chunk], i / R)]
    out += [(h, len(x) / R) for h in core.flush()]
    core.close()
    return out, core, tr


QUESTION = words_at("Can you check your name?", 0.5)  # last word ends at 1.95 s


def test_a_tail_in_the_same_clip_is_joined_to_its_sentence():
    script = QUESTION + words_at("Please!", 2.15)  # 0.2 s pause: one VAD segment
    out, core, _ = run(script, 4.0)
    assert [h.text for h, _ in out] == ["Can you check your name, please?"]
    assert out[0][0].t1 >= 2.4 and core.stats.tails_joined == 1


def test_a_tail_after_a_published_sentence_is_not_an_utterance_and_costs_it_no_latency():
    script = QUESTION + words_at("Please!", 2.45) + words_at("Sit down.", 4.0)
    out, core, _ = run(script, 6.0)
    assert [h.text for h, _ in out] == ["Can you check your name?", "Sit down."]
    assert out[0][1] < 2.45  # published before the tail was even spoken
    assert core.stats.tails_absorbed == 1 and core.stats.sentences == 2


def test_a_thank_you_long_after_a_sentence_is_its_own_sentence():
    out, core, _ = run(QUESTION + words_at("Thank you.", 3.2), 5.0)
    assert [h.text for h, _ in out] == ["Can you check your name?", "Thank you."]
    assert core.stats.tails_absorbed == 0


def test_a_short_clip_that_may_carry_consent_is_never_a_tail():
    out, _, _ = run(QUESTION + words_at("Okay?", 2.45), 4.0)
    assert [h.text for h, _ in out] == ["Can you check your name?", "Okay?"]


def test_a_tail_joins_a_sentence_waiting_for_confirmation():
    script = words_at("Roll up your sleeve for me.", 0.5) + words_at("Please.", 2.75)
    out, core, _ = run(script, 6.0, confirm_s=2.0)
    assert [h.text for h, _ in out] == ["Roll up your sleeve for me, please."]
    assert core.stats.tails_joined == 1


def test_tails_off_keeps_every_clip():
    out, _, _ = run(QUESTION + words_at("Please!", 2.45), 4.0, tail_gap_s=0.0)
    assert [h.text for h, _ in out] == ["Can you check your name?", "Please!"]


@pytest.mark.parametrize("end_silence_s", [0.0, 0.15])
def test_a_finished_sentence_ends_after_end_silence_s(end_silence_s):
    out, core, _ = run(QUESTION, 3.0, speculate=True, pause_s=0.06, end_silence_s=end_silence_s)
    assert [h.text for h, _ in out] == ["Can you check your name?"]
    waited = out[0][1] - 1.95
    if end_silence_s:
        assert core.stats.early_ends == 1 and waited < 0.3
    else:
        assert core.stats.early_ends == 0 and waited >= 0.3


def test_an_unfinished_transcript_does_not_end_early():
    # a 0.25 s pause after "your": longer than end_silence_s, shorter than min_silence_s
    script = words_at("Can you check your", 0.5) + words_at("name for me?", 1.9)
    out, core, _ = run(script, 4.0, speculate=True, pause_s=0.06, end_silence_s=0.15)
    assert [h.text for h, _ in out] == ["Can you check your name for me?"]
    assert core.stats.segments == 1 and core.stats.early_ends == 1  # only at the real end


def test_a_pause_behind_a_stale_speculation_is_started_when_the_worker_is_free():
    gate = threading.Event()
    # a 0.1 s dip inside the sentence starts a speculation that is then discarded
    script = words_at("Can you", 0.5) + words_at("check your name?", 1.2)
    tr = ScriptedTranscriber(script, gate)
    core = StreamingASR(tr, LevelVad(), StreamOptions(speculate=True, pause_s=0.06))
    x = audio_for(script, 3.5)
    out, released = [], False
    for i in range(0, len(x), 512):
        out += core.feed(x[i : i + 512], i / R)
        if core.stats.speculations_deferred and not released:
            gate.set()  # the stale speculation finishes now
            core._running.result(timeout=10)
            released = True
    out += core.flush()
    core.close()
    assert released and [h.text for h in out] == ["Can you check your name?"]
    assert core.stats.speculations_used == 1 and len(tr.calls) == 2  # no third, synchronous run
