"""Pure helpers of the Whisper wrapper (no model)."""

from __future__ import annotations

from services.asr.transcriber import repeats


def test_a_phrase_repeated_at_once_is_degenerate_but_a_restart_is_not():
    assert repeats("and so my fellow america and so my fellow america")
    assert repeats("Take a deep breath. Take a deep breath.")
    assert not repeats("Can I, can I check your name, please?")  # two words: a speaker restarting
    assert not repeats("ask not what your country can do for you, ask what you can do for your country")
    assert not repeats("")


def test_a_degenerate_short_window_is_retried_at_twenty_seconds_before_thirty():
    """The order of the fallbacks, with the decoders scripted (no model): 10 s fails,
    20 s gives words, so the 30 s path is never run and nothing counts as a fallback."""
    import numpy as np

    from services.asr.sentences import Word
    from services.asr.transcriber import RETRY_WINDOW_S, WhisperTranscriber

    tried: list[float] = []
    word = Word("Breathe.", 0, 16000)

    def short(clip, offset, window_s):
        tried.append(window_s)
        return ([word] if window_s >= RETRY_WINDOW_S else None), window_s

    def standard(clip, offset, prompt):
        tried.append(30.0)
        return [word], "en"

    t = object.__new__(WhisperTranscriber)
    t.window_s, t.language, t.fallbacks = 10.0, "en", 0
    t._short_window, t._standard = short, standard
    out = t.transcribe(np.zeros(16000, np.float32), 0)
    assert tried == [10.0, RETRY_WINDOW_S] and out.window_s == RETRY_WINDOW_S and t.fallbacks == 0
    tried.clear()
    t._short_window = lambda clip, offset, window_s: (tried.append(window_s), (None, window_s))[1]
    out = t.transcribe(np.zeros(16000, np.float32), 0)
    assert tried == [10.0, RETRY_WINDOW_S, 30.0] and out.window_s == 30.0 and t.fallbacks == 1
