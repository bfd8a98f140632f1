"""faster-whisper on one speech segment -> timed words (the only model code).

``WhisperTranscriber`` loads the CTranslate2 model named in the settings (see
services.asr.models) when it is built, never at import. ``transcribe(clip, offset, prompt)``
returns the words with absolute sample indices (``offset`` = index of the clip's
first sample on the core's 16 kHz timeline). Segments Whisper itself marks as
no-speech (``no_speech_prob`` high and ``avg_logprob`` low, Whisper's own rule) are
dropped, so a cough or a door does not become a sentence.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from services.asr.models import resolve_model
from services.asr.sentences import Word

log = logging.getLogger(__name__)
RATE = 16000


@dataclass(frozen=True)
class Transcript:
    words: list[Word]
    language: str
    seconds: float  #: wall time spent


class WhisperTranscriber:
    """faster-whisper with word timestamps; one call per speech segment."""

    def __init__(self, model: str = "tiny.en", device: str = "cpu", compute_type: str = "int8",
                 cpu_threads: int = 2, beam_size: int = 1, language: str | None = "en",
                 models_dir: str | None = None, no_speech_threshold: float = 0.6,
                 logprob_threshold: float = -1.0):
        from faster_whisper import WhisperModel

        path = resolve_model(model, models_dir)
        self.model_name = model if model in ("tiny.en", "base") else path.name
        self.beam_size, self.language = beam_size, language
        self.no_speech_threshold, self.logprob_threshold = no_speech_threshold, logprob_threshold
        log.info("loading whisper %s from %s (%s, %s)", self.model_name, path, device, compute_type)
        logging.getLogger("faster_whisper").setLevel(logging.WARNING)  # it logs every segment at INFO
        self._model = WhisperModel(str(path), device=device, compute_type=compute_type,
                                   cpu_threads=cpu_threads, local_files_only=True)
        if language and not self._model.model.is_multilingual and language != "en":
            raise ValueError(f"model {self.model_name} is English-only; language {language!r} unavailable")

    def warm_up(self) -> None:
        """One decode of a short tone so the first real segment is not slower."""
        t = np.arange(RATE // 2) / RATE
        self.transcribe((0.05 * np.sin(2 * np.pi * 220 * t)).astype(np.float32), 0)

    def transcribe(self, clip: np.ndarray, offset: int, prompt: str | None = None) -> Transcript:
        import time

        t_start = time.perf_counter()
        segments, info = self._model.transcribe(
            np.asarray(clip, np.float32), language=self.language, beam_size=self.beam_size,
            word_timestamps=True, vad_filter=False, condition_on_previous_text=False,
            temperature=0.0, without_timestamps=False, initial_prompt=prompt or None)
        words: list[Word] = []
        for seg in segments:
            if seg.no_speech_prob > self.no_speech_threshold and seg.avg_logprob < self.logprob_threshold:
                log.debug("dropped no-speech segment %r (p=%.2f)", seg.text, seg.no_speech_prob)
                continue
            for w in seg.words or []:
                s = offset + int(round(w.start * RATE))
                e = max(s + 1, offset + int(round(w.end * RATE)))
                words.append(Word(w.word, s, min(e, offset + len(clip)), float(w.probability)))
        return Transcript(words, info.language or (self.language or ""), time.perf_counter() - t_start)
