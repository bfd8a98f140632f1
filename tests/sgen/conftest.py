"""sgen fixtures: speech made here with espeak-ng (our own sentences, never the
shared transcripts), read as int16 mono."""

from __future__ import annotations

import shutil
import subprocess
import threading
import time

import numpy as np
import pytest
import soundfile as sf

SENTENCES = (
    "The little red kite circled slowly above the quiet harbour before landing.",
    "Please remember that we can talk about anything you want later today.",
    "Your results came back and they look really good, so there is nothing to worry about.",
    "Maybe we could try a different approach next week if this one does not help.",
    "Every morning the baker opens his shop at seven and sells warm bread.",
    "I think the weather will be nicer on Thursday, so bring a light jacket.",
)


@pytest.fixture(scope="session")
def speech(tmp_path_factory) -> list[tuple[str, np.ndarray, int]]:
    """(text, int16 samples, sample rate) per sentence, at 16 kHz like ASR's utterances."""
    exe = shutil.which("espeak-ng")
    if exe is None:
        pytest.skip("espeak-ng is not installed (deploy/test.sh installs it)")
    out = []
    d = tmp_path_factory.mktemp("speech")
    for i, text in enumerate(SENTENCES):
        wav = d / f"s{i}.wav"
        subprocess.run([exe, "-s", str(150 + 10 * (i % 3)), "-w", str(wav), text], check=True)
        x, sr = sf.read(str(wav), dtype="int16")
        # 22.05 kHz -> 16 kHz like the utterances ASR publishes
        n = int(round(len(x) * 16000 / sr))
        x16 = np.interp(np.linspace(0, len(x) - 1, n), np.arange(len(x)), x.astype(float)).astype(np.int16)
        out.append((text, x16, 16000))
    return out


def wait_until(pred, timeout: float = 10.0) -> bool:
    """Wait on a condition (checked at short intervals) until true or timeout."""
    ev = threading.Event()
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return True
        ev.wait(0.01)
    return bool(pred())
