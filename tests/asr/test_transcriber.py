"""Pure helpers of the Whisper wrapper (no model)."""
from __future__ import annotations

from services.asr.transcriber import repeats


def test_a_phrase_repeated_at_once_is_degenerate_but_a_restart_is_not():
    assert repeats("and so my fellow america and so my fellow america")
    assert repeats("Take a deep breath. Take a deep breath.")
    assert not repeats("Can I, can I check your name, please?")  # two words: a speaker restarting
    assert not repeats("ask not what your country can do for you, ask what you can do for your country")
    assert not repeats("")
