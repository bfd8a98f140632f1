"""A sample consultation for the demo: clinician sentences from the shared
transcripts (referenced by file and id in demo_sentences.tsv, never copied into
the project), spoken with espeak-ng into one 16 kHz mono track with pauses.

Speaking evaluation sentences is not training: nothing here feeds a model.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REFS = Path(__file__).with_name("demo_sentences.tsv")
RATE = 16000


class ConsultationError(RuntimeError):
    """The sample consultation cannot be made (missing data or espeak-ng)."""


@dataclass(frozen=True)
class Line:
    ref: str  #: "<file>:<sentence id>"
    text: str
    expected: str  #: the speech act a human would give it (shown in the summary only)
    t0: float = 0.0  #: where the sentence starts in the track (s)
    t1: float = 0.0


def clean(text: str) -> str:
    """Tokenised transcript text back to speakable text ("uh , now" -> "uh, now")."""
    text = re.sub(r"\s+([,.?!;:])", r"\1", text)
    return re.sub(r"\s+", " ", text).strip()


def load_lines(shared: Path, refs: Path = REFS) -> list[Line]:
    rows = [r.split("\t") for r in refs.read_text().splitlines()[1:] if r.strip()]
    by_file: dict[str, dict[str, str]] = {}
    lines = []
    for ref, expected in rows:
        fname, sid = ref.split(":", 1)
        if fname not in by_file:
            path = shared / "data" / "transcripts" / fname
            if not path.is_file():
                raise ConsultationError(f"{path} is missing: the demo speaks sentences from the shared transcripts")
            by_file[fname] = dict(
                ln.split("\t", 1) for ln in path.read_text(errors="replace").splitlines() if "\t" in ln
            )
        text = by_file[fname].get(sid)
        if text is None:
            raise ConsultationError(f"sentence {sid} not found in {fname}")
        lines.append(Line(ref, clean(text), expected))
    return lines


def load_own_lines(path: Path) -> list[Line]:
    """A script of the user's own sentences: TSV ``text<TAB>expected`` with a header."""
    try:
        rows = [r.split("\t") for r in path.read_text().splitlines()[1:] if r.strip()]
    except OSError as exc:
        raise ConsultationError(f"cannot read {path}: {exc.strerror}") from None
    if not rows or any(len(r) != 2 for r in rows):
        raise ConsultationError(f"{path} must be TSV with a header and rows of text<TAB>expected")
    return [Line(f"{path.name}:{i}", r[0].strip(), r[1].strip()) for i, r in enumerate(rows)]


def speak(text: str, voice: str = "en-us", wpm: int = 155) -> np.ndarray:
    """espeak-ng's rendering of ``text`` as int16 at 16 kHz."""
    import soundfile as sf
    from scipy.signal import resample_poly

    exe = shutil.which("espeak-ng")
    if exe is None:
        raise ConsultationError("espeak-ng is not installed (apt-get install espeak-ng; deploy/demo.sh does it)")
    with tempfile.TemporaryDirectory() as d:
        wav = Path(d) / "s.wav"
        subprocess.run(
            [exe, "-v", voice, "-s", str(wpm), "-w", str(wav), text],
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        audio, rate = sf.read(wav, dtype="float32")
    if audio.ndim > 1:
        audio = audio.mean(axis=1)
    if rate != RATE:
        g = np.gcd(int(rate), RATE)
        audio = resample_poly(audio, RATE // g, int(rate) // g).astype(np.float32)
    return (np.clip(audio, -1, 1) * 32767).astype(np.int16)


def build_track(
    lines: list[Line], out_wav: Path, lead_s: float = 0.8, gap_s: float = 1.4, tail_s: float = 2.0
) -> list[Line]:
    """Speak every line into one track; returns the lines with their [t0, t1] in it."""
    import soundfile as sf

    parts = [np.zeros(int(lead_s * RATE), np.int16)]
    pos = len(parts[0])
    placed = []
    for ln in lines:
        speech = speak(ln.text)
        placed.append(Line(ln.ref, ln.text, ln.expected, pos / RATE, (pos + len(speech)) / RATE))
        parts += [speech, np.zeros(int(gap_s * RATE), np.int16)]
        pos += len(speech) + int(gap_s * RATE)
    parts.append(np.zeros(int(tail_s * RATE), np.int16))
    sf.write(out_wav, np.concatenate(parts), RATE, subtype="PCM_16")
    return placed
