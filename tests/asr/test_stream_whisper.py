"""The streaming core with real Whisper tiny.en (slow: a model load per session)."""

from __future__ import annotations

import numpy as np
import pytest

from services.asr.audio import load_file
from services.asr.metrics import wer
from services.asr.offline import run_samples
from services.asr.stream import ChunkRejected, StreamingASR, StreamOptions
from services.asr.vad import make_vad
from tests.asr.conftest import JFK, jfk_reference, similarity

pytestmark = pytest.mark.slow
R = 16000
T0 = 1_765_700_000.0  # a Unix time: sentences must come back on this clock


def core(tr, **kw) -> StreamingASR:
    return StreamingASR(tr, make_vad(kw.pop("vad", "silero")), StreamOptions(**kw))


def check_five(heard, speech, t_start: float = 0.0):
    assert len(heard) == len(speech.sentences), [h.text for h in heard]
    for h, ref, (a, b) in zip(heard, speech.sentences, speech.spans):
        assert similarity(h.text, ref) >= 0.6, (h.text, ref)
        mid = (h.t0 + h.t1) / 2 - t_start
        assert a - 0.1 <= mid <= b + 0.1, (h.text, h.t0 - t_start, h.t1 - t_start, a, b)
        assert h.t0 - t_start >= a - 0.45 and h.t1 - t_start <= b + 0.45
        assert h.audio.dtype == np.int16 and abs(len(h.audio) - (h.t1 - h.t0) * R) <= 1
        assert 0.0 <= h.confidence <= 1.0 and h.language == "en"
    assert all(x.t1 <= y.t0 for x, y in zip(heard, heard[1:]))


def test_jfk_words_match_the_reference(tiny):
    c = core(tiny, speculate=False)
    heard = run_samples(c, load_file(JFK))
    text = " ".join(h.text for h in heard)
    # 0.00-0.09 on earlier machines; 0.136 (3 of 22 words) on an AMD EPYC VM, where CTranslate2's int8 kernels differ.
    # A broken decoder or segmenter is far above this bound.
    assert wer(jfk_reference(), text) <= 0.15, text
    assert heard[0].t0 < 0.6 and heard[-1].t1 > 10.0


def test_five_spoken_sentences_come_out_as_five_sentences(tiny, clinic_speech):
    heard = run_samples(core(tiny, speculate=False), clinic_speech.samples, start=T0)
    check_five(heard, clinic_speech, T0)
    # the audio of each sentence is exactly the input samples of [t0, t1)
    h = heard[2]
    i0 = round((h.t0 - T0) * R)
    ref = (clinic_speech.samples[i0 : i0 + len(h.audio)] * 32768).round().clip(-32768, 32767)
    assert np.abs(h.audio.astype(np.int32) - ref.astype(np.int32)).max() <= 1


def test_speculation_gives_the_same_sentences(tiny, clinic_speech):
    c = core(tiny, speculate=True)
    heard = run_samples(c, clinic_speech.samples, chunk_ms=64, start=T0)
    check_five(heard, clinic_speech, T0)
    assert c.stats.speculations_used >= 4
    c.close()


def test_energy_vad_also_separates_the_sentences(tiny, clinic_speech):
    check_five(run_samples(core(tiny, vad="energy", speculate=False), clinic_speech.samples), clinic_speech)


def test_silence_and_faint_noise_yield_nothing(tiny):
    rng = np.random.default_rng(0)
    x = np.concatenate([np.zeros(2 * R), 0.002 * rng.standard_normal(3 * R)]).astype(np.float32)
    c = core(tiny)
    assert run_samples(c, x, start=T0) == []
    assert c.stats.segments == 0 and c.stats.audio_s == pytest.approx(5.0)


def test_sentences_follow_each_chunks_own_clock(tiny, clinic_speech):
    """A 2 s jump in the chunk clock shifts every later sentence by 2 s."""
    x = clinic_speech.samples
    cut = int((clinic_speech.spans[2][0] - 0.4) * R)  # in the silence before sentence 3
    c = core(tiny, speculate=False)
    heard = []
    for i in range(0, len(x), 1600):
        t0 = T0 + i / R + (2.0 if i >= cut else 0.0)
        heard += c.feed(x[i : i + 1600], t0)
    heard += c.flush()
    assert len(heard) == 5 and c.stats.gaps == 1
    for h, (a, _b) in zip(heard, clinic_speech.spans):
        shift = 2.0 if a * R >= cut else 0.0
        assert abs(h.t0 - T0 - shift - a) < 0.45


def test_overlapping_chunk_is_refused(tiny):
    c = core(tiny)
    c.feed(np.zeros(1600, np.float32), T0)
    with pytest.raises(ChunkRejected, match="overlaps"):
        c.feed(np.zeros(1600, np.float32), T0 + 0.02)
    assert c.feed(np.zeros(1600, np.float32), T0 + 0.1) == []


def test_sentence_broken_by_a_pause_is_rebuilt_when_confirming(tiny, tmp_path):
    """Whisper ends every clip with '.', so a mid-sentence pause splits the sentence in
    streaming mode; with confirm_s (offline) the lower-case continuation is merged back."""
    from tests.asr.conftest import espeak

    a = espeak("I am going to gently press", tmp_path / "a.wav")
    b = espeak("on your tummy now.", tmp_path / "b.wav")
    gap = np.zeros(int(0.5 * R), np.float32)
    x = np.concatenate([gap, a, gap, b, gap, gap])
    merged = run_samples(core(tiny, speculate=False, confirm_s=2.0), x)
    assert len(merged) == 1, [h.text for h in merged]
    assert similarity(merged[0].text, "I am going to gently press on your tummy now.") >= 0.8
    voiced = np.nonzero(np.abs(x) > 0.01)[0] / R
    assert abs(merged[0].t0 - voiced[0]) < 0.25 and abs(merged[0].t1 - voiced[-1]) < 0.3
    assert abs(len(merged[0].audio) - (merged[0].t1 - merged[0].t0) * R) <= 1
    split = run_samples(core(tiny, speculate=False), x)
    assert 1 <= len(split) <= 2


def test_the_short_whisper_window_gives_the_same_sentences(tiny_fast, clinic_speech):
    fallbacks = tiny_fast.fallbacks
    c = core(tiny_fast, speculate=True, pause_s=0.06)
    heard = run_samples(c, clinic_speech.samples, chunk_ms=64, start=T0)
    check_five(heard, clinic_speech, T0)
    c.close()
    assert tiny_fast.transcribe(clinic_speech.samples[: 3 * R], 0).window_s == 10.0
    assert tiny_fast.fallbacks == fallbacks  # clear speech never needs the 30 s window
    # real speech: a clip the short window gets wrong is redone with 30 s
    jfk = run_samples(core(tiny_fast, speculate=False), load_file(JFK))
    assert wer(jfk_reference(), " ".join(h.text for h in jfk)) <= 0.10


def test_a_clip_longer_than_the_window_limit_uses_whispers_30_s(tiny_fast):
    rng = np.random.default_rng(1)
    x = (0.002 * rng.standard_normal(int(29.5 * R))).astype(np.float32)
    assert tiny_fast.transcribe(x, 0).window_s == 30.0


@pytest.mark.parametrize("pause_s", [0.15, 0.45])
def test_a_please_after_a_pause_stays_with_its_sentence(tiny_fast, tmp_path, pause_s):
    from tests.asr.conftest import espeak

    def voiced(x):  # espeak pads its output with silence: keep the voice only
        loud = np.nonzero(np.abs(x) > 0.01)[0]
        return x[loud[0] : loud[-1] + 1]

    a = voiced(espeak("Could you roll up your sleeve for me", tmp_path / "a.wav"))
    b = voiced(espeak("please", tmp_path / "b.wav"))
    gap = np.zeros(int(0.5 * R), np.float32)
    x = np.concatenate([gap, a, np.zeros(int(pause_s * R), np.float32), b, gap, gap])
    c = core(tiny_fast, speculate=False, pause_s=0.06)
    heard = run_samples(c, x)
    assert len(heard) == 1, [h.text for h in heard]
    assert similarity(heard[0].text, "Could you roll up your sleeve for me") >= 0.8
    if pause_s > c.opt.min_silence_s:  # two clips: "please" joined or, once its sentence is out, absorbed
        assert c.stats.segments == 2 and c.stats.tails_joined + c.stats.tails_absorbed == 1
