"""The embedded generator: limits, VMAX, rest at the ends, variation, beat alignment."""

from __future__ import annotations

import numpy as np

from common.joints import REST_POSE, VMAX, within_limits
from services.sgen.embedded import EmbeddedOptions, generate
from services.sgen.metrics import align_score, motion_beats, random_baseline
from services.sgen.prosody import analyse


def test_motion_stays_inside_limits_and_vmax(speech):
    for text, x, sr in speech:
        for seed in (0, 1, 2):
            for amp in (1.0, 1.5):
                g = generate(x, sr, text, seed=seed, opts=EmbeddedOptions(amplitude=amp))
                assert within_limits(g.angles)
                v = np.abs(np.diff(g.angles, axis=0)) / np.diff(g.times)[:, None]
                assert np.all(v <= VMAX + 1e-9)
                assert g.times[0] == 0 and abs(g.times[-1] - len(x) / sr) < 1e-9
                assert np.allclose(g.angles[0], REST_POSE) and np.allclose(g.angles[-1], REST_POSE)
                assert g.info["strokes"] >= 2 and g.info["generator"] == "embedded"


def test_duration_follows_the_sentence_not_the_audio(speech):
    text, x, sr = speech[0]
    g = generate(x, sr, text, seed=3, duration=len(x) / sr + 0.5)
    assert abs(g.times[-1] - (len(x) / sr + 0.5)) < 1e-9
    assert within_limits(g.angles)


def test_seeded_variation(speech):
    text, x, sr = speech[1]
    a = generate(x, sr, text, seed=1)
    b = generate(x, sr, text, seed=1)
    c = generate(x, sr, text, seed=2)
    assert np.array_equal(a.angles, b.angles)
    assert np.abs(a.angles - c.angles).max() > 0.1
    # two different sentences never give the same motion
    t2, x2, sr2 = speech[2]
    d = generate(x2, sr2, t2, seed=1)
    n = min(len(a.angles), len(d.angles))
    assert np.abs(a.angles[:n] - d.angles[:n]).max() > 0.1


def test_beat_alignment_clearly_above_random_timing(speech):
    scores, bases = [], []
    for i, (text, x, sr) in enumerate(speech):
        g = generate(x, sr, text, seed=i)
        onsets = analyse(x, sr).onsets
        beats = motion_beats(g.times, g.angles)
        s = align_score(beats, onsets)
        b = random_baseline(len(beats), g.times[0], g.times[-1], onsets, seed=i)
        scores.append(s)
        bases.append(b)
        assert s > b, (text, s, b)
    assert np.mean(scores) > np.mean(bases) + 0.2, (scores, bases)
    # and a generator whose strokes ignore the speech lands near the baseline
    rng = np.random.default_rng(0)
    text, x, sr = speech[0]
    p = analyse(x, sr)
    shuffled = p.onsets.copy()
    rng.shuffle(shuffled)
    fake = shuffled + rng.uniform(-0.3, 0.3, len(shuffled))
    assert align_score(np.sort(fake), p.onsets) < np.mean(scores) - 0.15


def test_word_cues_pick_the_shape(speech):
    _, x, sr = speech[3]
    g = generate(x, sr, " ".join(["maybe"] * 14), seed=0)
    assert g.info["gestures"] and set(g.info["gestures"]) == {"shrug"}
    g = generate(x, sr, " ".join(["everything"] * 14), seed=0)
    assert set(g.info["gestures"]) == {"open_palms"}


def test_silence_and_tiny_audio_stay_at_rest():
    for n in (0, 100, 16000):
        g = generate(np.zeros(n, np.int16), 16000, "", seed=0, duration=max(n / 16000, 0.5))
        assert g.info["strokes"] == 0
        assert np.allclose(g.angles, REST_POSE)
