"""Segmenter on synthetic probabilities; Silero streaming equals faster-whisper's pass."""

from __future__ import annotations

import numpy as np
import pytest

from services.asr.vad import WINDOW, EnergyVad, Segmenter, SileroVad, make_vad

R = 16000


def probs(pattern: list[tuple[float, float]]) -> np.ndarray:
    """(seconds, probability) runs -> one probability per 512-sample window."""
    return np.concatenate([np.full(int(round(s * R / WINDOW)), p) for s, p in pattern])


def run(seg: Segmenter, p: np.ndarray, step: int = 3):
    events = []
    for i in range(0, len(p), step):
        events += seg.process(p[i : i + step], i * WINDOW)
    return events


def test_speech_then_silence_gives_pause_then_end_at_speech_end():
    seg = Segmenter(min_silence_s=0.3, pause_s=0.1)
    ev = run(seg, probs([(0.5, 0.0), (1.0, 0.9), (1.0, 0.0)]))
    assert [e.kind for e in ev] == ["pause", "end"]
    start, end = ev[-1].start, ev[-1].end
    assert abs(start / R - 0.5) < 0.04 and abs(end / R - 1.5) < 0.04
    assert ev[0].start == start and ev[0].end == end
    assert not seg.in_speech


def test_short_dip_resumes_without_ending_the_segment():
    seg = Segmenter(min_silence_s=0.3, pause_s=0.1)
    ev = run(seg, probs([(1.0, 0.9), (0.2, 0.05), (1.0, 0.9), (0.5, 0.0)]))
    assert [e.kind for e in ev] == ["pause", "resume", "pause", "end"]
    assert abs(ev[-1].end / R - 2.2) < 0.04


def test_probability_between_thresholds_neither_starts_nor_ends():
    seg = Segmenter(threshold=0.5)
    ev = run(seg, probs([(2.0, 0.45), (1.0, 0.9), (1.0, 0.4), (0.5, 0.9), (0.5, 0.0)]))
    # 0.45 never starts a segment; 0.4 (above the 0.35 end threshold) never ends one
    assert [e.kind for e in ev] == ["pause", "end"]
    assert ev[-1].start / R == pytest.approx(2.0, abs=0.04)
    assert ev[-1].end / R == pytest.approx(4.5, abs=0.04)


def test_too_short_blips_are_ignored():
    seg = Segmenter(min_speech_s=0.25)
    assert run(seg, probs([(0.1, 0.9), (1.0, 0.0), (0.06, 0.95), (1.0, 0.0)])) == []


def test_long_speech_is_cut_at_the_quietest_window_of_its_second_half():
    p = probs([(8.0, 0.9)])
    p[200] = 0.5  # 6.4 s: the quietest point in the second half
    seg = Segmenter(max_segment_s=8.0)
    ev = run(seg, np.concatenate([p, probs([(4.0, 0.9), (1.0, 0.0)])]))
    ends = [e for e in ev if e.kind == "end"]
    assert len(ends) == 2
    assert ends[0].end == 200 * WINDOW
    assert ends[1].start == 200 * WINDOW


def test_flush_closes_the_segment_in_progress():
    seg = Segmenter()
    assert run(seg, probs([(1.0, 0.9)])) == []
    ev = seg.flush(R)
    assert [(e.kind, e.end) for e in ev] == [("end", R)]
    assert seg.flush(2 * R) == []


def test_silero_streaming_matches_faster_whisper_offline():
    from faster_whisper.audio import decode_audio
    from faster_whisper.vad import get_vad_model

    from tests.asr.conftest import JFK

    x = decode_audio(str(JFK), sampling_rate=R)
    n = len(x) // WINDOW * WINDOW
    offline = np.asarray(get_vad_model()(x[:n])).reshape(-1)
    vad, got, i = SileroVad(), [], 0
    rng = np.random.default_rng(0)
    while i < n:  # uneven chunk sizes, whole windows each
        k = int(rng.integers(1, 8)) * WINDOW
        got.append(vad.probs(x[i : min(n, i + k)]))
        i += k
    streamed = np.concatenate(got)
    assert streamed.shape == offline.shape
    assert np.max(np.abs(streamed - offline)) < 1e-4
    assert streamed.max() > 0.9 and streamed[:5].max() < 0.5


def test_silero_on_silence_and_noise_gives_no_speech():
    vad = make_vad("silero")
    rng = np.random.default_rng(1)
    quiet = np.concatenate([np.zeros(R * 2), 0.003 * rng.standard_normal(R * 2)]).astype(np.float32)
    p = vad.probs(quiet[: len(quiet) // WINDOW * WINDOW])
    assert p.max() < 0.5
    assert run(Segmenter(), p) == []


def test_energy_vad_follows_a_tone_over_noise():
    rng = np.random.default_rng(2)
    t = np.arange(R) / R
    tone = 0.3 * np.sin(2 * np.pi * 300 * t)
    x = np.concatenate([0.002 * rng.standard_normal(R), tone, 0.002 * rng.standard_normal(R)]).astype(np.float32)
    p = EnergyVad().probs(x[: len(x) // WINDOW * WINDOW])
    w = R // WINDOW
    assert p[: w - 1].max() < 0.5
    assert p[w + 2 : 2 * w - 2].min() > 0.9
    assert p[2 * w + 2 :].max() < 0.5


def test_unknown_vad_name_lists_accepted():
    with pytest.raises(ValueError, match="silero, energy"):
        make_vad("webrtc")


def test_a_quiet_segment_can_be_ended_early_at_its_silence():
    seg = Segmenter(min_silence_s=0.3, pause_s=0.06)
    ev = run(seg, probs([(0.5, 0.0), (1.0, 0.9), (0.16, 0.0)]))
    assert [e.kind for e in ev] == ["pause"] and seg.in_speech
    assert abs(seg.silence(int(1.66 * R)) / R - 0.16) < 0.04
    end = seg.end_now()
    assert end is not None and end.kind == "end" and (end.start, end.end) == (ev[0].start, ev[0].end)
    assert not seg.in_speech and seg.silence(int(2 * R)) == 0 and seg.end_now() is None
    # while speech goes on there is nothing to end
    seg.process(probs([(0.5, 0.9)]), int(3 * R))
    assert seg.end_now() is None and seg.silence(int(3.5 * R)) == 0
