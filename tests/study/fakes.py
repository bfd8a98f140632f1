"""Fakes for the study kit: a voice and gesture makers that need no model."""

from __future__ import annotations

import numpy as np

from common.joints import REST_POSE

RATE = 16000


def voice(text: str) -> tuple[np.ndarray, int]:
    """A tone lasting 0.25 s a word (fails on the word 'mute', to test a sentence that cannot be made)."""
    if "mute" in text.split():
        raise RuntimeError("this voice cannot say 'mute'")
    n = int(0.25 * len(text.split()) * RATE)
    t = np.arange(n) / RATE
    return (0.3 * np.sin(2 * np.pi * 220 * t) * 32767).astype(np.int16), RATE


def wave(duration: float, amp: float, n: int = 21) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, duration, n)
    a = np.tile(REST_POSE, (n, 1))
    a[:, 6] = REST_POSE[6] - amp * np.sin(np.pi * t / duration)
    a[:, 7] = REST_POSE[7] - 0.3 * amp * np.sin(np.pi * t / duration)
    return t, a


class Gestures:
    def __init__(self):
        self.calls: list[tuple[str, str, float]] = []

    def mimic(self, sentence, speech_s):
        self.calls.append(("mimic", sentence.id, speech_s))
        return wave(7.8, 1.2)  # a whole clip's gesture: the kit fits it to the speech

    def sgen(self, sentence, samples, rate):
        self.calls.append(("sgen", sentence.id, len(samples) / rate))
        return wave(len(samples) / rate, 0.6)
