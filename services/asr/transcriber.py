"""faster-whisper on one speech segment -> timed words (the only model code).

``WhisperTranscriber`` loads the CTranslate2 model named in the settings (see
services.asr.models) when it is built, never at import. ``transcribe(clip, offset, prompt)``
returns the words with absolute sample indices (``offset`` = index of the clip's
first sample on the core's 16 kHz timeline). Clips Whisper itself marks as
no-speech (``no_speech_prob`` high and ``avg_logprob`` low, Whisper's own rule) are
dropped, so a cough or a door does not become a sentence.

Short encoder window (``window_s``)
-----------------------------------
Whisper's encoder always sees 30 s: faster-whisper pads every clip to 3000 mel frames,
and on a 2-core CPU the encoder of tiny.en then takes ~0.37 s of the ~0.45 s a
3 s sentence costs, however short the clip. The encoder itself accepts fewer frames
(its positional embedding is simply cut), so a clip of ``n`` seconds is padded with
silence to ``max(window_s, n + 1 s)`` only (never more than 30 s) and decoded here
with CTranslate2 directly: encode, greedy/beam generation *with* timestamp tokens
(without them a short window loops on repeated text), then the cross-attention
alignment for word times, as faster-whisper does. Measured on our espeak clinician
sentences and jfk.flac (benchmarks/asr_bench.py): the same WER at 10 s, ~0.13 s per
sentence instead of ~0.45 s. A result that looks degenerate (compression ratio above
2.4, Whisper's own rule; a run of three or more words repeated at once, which the
ratio misses in a short text: jfk.flac's first clip gave "and so my fellow america
and so my fellow america"; the token budget used up) or unsure (mean log probability
below ``logprob_threshold``, Whisper's own rule for a failed decode) is decoded again at
20 s, and if that fails too the standard way with the 30 s window; so is a clip longer
than 29 s or one with a prompt.
``window_s = 0`` (the default here; the service's setting is 10) always uses the
standard 30 s path.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numpy as np

from services.asr.models import DeviceError, resolve_model
from services.asr.sentences import Word

log = logging.getLogger(__name__)
RATE = 16000
HOP = 160  #: mel frame = 10 ms
TOKENS_PER_S = 50  #: encoder frames per second (alignment time unit)
MAX_WINDOW_S = 30
#: a degenerate short-window result is decoded once more at this window before the 30 s path
#: (jfk.flac's looping clips decode cleanly at 20 s, at ~0.25 s instead of ~0.45 s)
RETRY_WINDOW_S = 20
_PREPEND = "\"'\u201c\u00bf([{-"
_APPEND = "\"'.\u3002,\uff0c!\uff01?\uff1f:\uff1a\u201d)]}\u3001"


@dataclass(frozen=True)
class Transcript:
    words: list[Word]
    language: str
    seconds: float  #: wall time spent
    window_s: float = 30.0  #: encoder window used


def repeats(text: str, n: int = 3) -> bool:
    """True when a run of ``n`` or more words follows itself at once ("and so my fellow
    and so my fellow"): the loop a short window sometimes falls into."""
    w = [t for t in (x.strip(".,?!;:\"'").lower() for x in text.split()) if t]
    for size in range(n, len(w) // 2 + 1):
        for i in range(len(w) - 2 * size + 1):
            if w[i : i + size] == w[i + size : i + 2 * size]:
                return True
    return False


def check_device(device: str) -> None:
    """Raise DeviceError when ``device`` is "cuda" and CTranslate2 sees no CUDA GPU."""
    if device != "cuda":
        return
    import ctranslate2

    try:
        n = ctranslate2.get_cuda_device_count()
    except Exception:
        n = 0
    if n < 1:
        raise DeviceError(
            "device cuda requested but CTranslate2 finds no CUDA GPU here; "
            "use --device cpu (compute_type int8) or run on the GPU host"
        )


class WhisperTranscriber:
    """faster-whisper with word timestamps; one call per speech segment."""

    def __init__(
        self,
        model: str = "tiny.en",
        device: str = "cpu",
        compute_type: str = "int8",
        cpu_threads: int = 2,
        beam_size: int = 1,
        language: str | None = "en",
        models_dir: str | None = None,
        no_speech_threshold: float = 0.6,
        logprob_threshold: float = -1.0,
        window_s: float = 0.0,
    ):
        path = resolve_model(model, models_dir)
        check_device(device)
        from faster_whisper import WhisperModel
        from faster_whisper.tokenizer import Tokenizer

        self.model_name = model if model in ("tiny.en", "base") else path.name
        self.beam_size, self.language = beam_size, language
        self.no_speech_threshold, self.logprob_threshold = no_speech_threshold, logprob_threshold
        self.window_s = float(window_s)
        self.fallbacks = 0  #: short-window results decoded again with 30 s
        log.info("loading whisper %s from %s (%s, %s)", self.model_name, path, device, compute_type)
        logging.getLogger("faster_whisper").setLevel(logging.WARNING)  # it logs every segment at INFO
        try:
            self._model = WhisperModel(
                str(path), device=device, compute_type=compute_type, cpu_threads=cpu_threads, local_files_only=True
            )
        except ValueError as exc:  # e.g. a compute type the device does not support
            raise DeviceError(
                f"cannot load {self.model_name} on {device} with compute_type "
                f"{compute_type}: {str(exc).splitlines()[0]}"
            ) from None
        if language and not self._model.model.is_multilingual and language != "en":
            raise ValueError(f"model {self.model_name} is English-only; language {language!r} unavailable")
        self._tok = Tokenizer(
            self._model.hf_tokenizer, self._model.model.is_multilingual, task="transcribe", language=language or "en"
        )

    def warm_up(self) -> None:
        """One decode of a short tone so the first real segment is not slower."""
        t = np.arange(RATE // 2) / RATE
        self.transcribe((0.05 * np.sin(2 * np.pi * 220 * t)).astype(np.float32), 0)

    def transcribe(self, clip: np.ndarray, offset: int, prompt: str | None = None) -> Transcript:
        t_start = time.perf_counter()
        clip = np.asarray(clip, np.float32).reshape(-1)
        if self.window_s > 0 and not prompt and len(clip) <= (MAX_WINDOW_S - 1) * RATE:
            # the short window, then once more at RETRY_WINDOW_S (still cheaper than 30 s)
            for w_s in dict.fromkeys((self.window_s, max(self.window_s, RETRY_WINDOW_S))):
                words, window = self._short_window(clip, offset, w_s)
                if words is not None:
                    return Transcript(words, self.language or "en", time.perf_counter() - t_start, window)
            self.fallbacks += 1
        words, language = self._standard(clip, offset, prompt)
        return Transcript(words, language, time.perf_counter() - t_start, float(MAX_WINDOW_S))

    # -- the standard path: faster-whisper, 30 s window -------------------------
    def _standard(self, clip: np.ndarray, offset: int, prompt: str | None) -> tuple[list[Word], str]:
        segments, info = self._model.transcribe(
            clip,
            language=self.language,
            beam_size=self.beam_size,
            word_timestamps=True,
            vad_filter=False,
            condition_on_previous_text=False,
            temperature=0.0,
            without_timestamps=False,
            initial_prompt=prompt or None,
        )
        words: list[Word] = []
        for seg in segments:
            if seg.no_speech_prob > self.no_speech_threshold and seg.avg_logprob < self.logprob_threshold:
                log.debug("dropped no-speech segment %r (p=%.2f)", seg.text, seg.no_speech_prob)
                continue
            for w in seg.words or []:
                words.append(self._word(w.word, w.start, w.end, w.probability, offset, len(clip)))
        return words, info.language or (self.language or "")

    # -- the short-window path: CTranslate2 directly ----------------------------
    def _short_window(self, clip: np.ndarray, offset: int, window_s: float) -> tuple[list[Word] | None, float]:
        """Words of ``clip`` decoded with an encoder window of ``window_s``, or None (degenerate)."""
        from faster_whisper.transcribe import (
            get_compression_ratio,
            get_ctranslate2_storage,
            get_suppressed_tokens,
            merge_punctuations,
        )

        fw, tok = self._model, self._tok
        clip_s = len(clip) / RATE
        window = float(min(MAX_WINDOW_S, max(window_s, math.ceil(clip_s + 1.0))))
        n_win = int(window * RATE)
        # as faster-whisper does: the clip's own mel, then zeros (a quiet floor) to the window
        mel = fw.feature_extractor(clip)[:, : len(clip) // HOP]
        mel = np.pad(mel, ((0, 0), (0, n_win // HOP - mel.shape[1])))
        enc = fw.model.encode(get_ctranslate2_storage(np.ascontiguousarray(mel[None])))
        prompt = list(tok.sot_sequence)
        budget = min(fw.max_length - len(prompt), int(16 + 15 * clip_s))
        res = fw.model.generate(
            enc,
            [prompt],
            beam_size=self.beam_size,
            max_length=len(prompt) + budget,
            return_scores=True,
            return_no_speech_prob=True,
            suppress_blank=True,
            suppress_tokens=list(get_suppressed_tokens(tok, [-1])),
            max_initial_timestamp_index=round(1.0 * TOKENS_PER_S),
        )[0]
        tokens = res.sequences_ids[0]
        text_tokens = [t for t in tokens if t < tok.eot]
        text = tok.decode(text_tokens).strip()
        if len(tokens) >= budget - 1 or (text and get_compression_ratio(text) > 2.4) or repeats(text):
            log.debug("short window gave a degenerate result (%d tokens): %r", len(tokens), text[:80])
            return None, window
        avg_logprob = res.scores[0] * len(tokens) / (len(tokens) + 1)
        if res.no_speech_prob > self.no_speech_threshold and avg_logprob < self.logprob_threshold:
            log.debug("dropped no-speech clip %r (p=%.2f)", text, res.no_speech_prob)
            return [], window
        if avg_logprob < self.logprob_threshold:  # Whisper's own "decoding failed" rule
            log.debug("short window unsure (avg logprob %.2f): %r", avg_logprob, text[:80])
            return None, window
        if not text_tokens:
            return [], window
        n_frames = min(len(clip), n_win) // HOP
        al = fw.model.align(enc, tok.sot_sequence, [text_tokens], n_frames, median_filter_width=7)[0]
        pairs = np.asarray(al.alignments, np.int64).reshape(-1, 2)
        words, word_tokens = tok.split_to_word_tokens(text_tokens + [tok.eot])
        if len(word_tokens) <= 1 or len(pairs) == 0:  # text but no alignment: let faster-whisper do it
            return None, window
        bounds = np.pad(np.cumsum([len(t) for t in word_tokens[:-1]]), (1, 0))
        jumps = np.pad(np.diff(pairs[:, 0]), (1, 0), constant_values=1).astype(bool)
        jump_t = pairs[jumps, 1] / TOKENS_PER_S
        if bounds[-1] >= len(jump_t):  # alignment shorter than the tokens: let faster-whisper do it
            return None, window
        probs = np.asarray(al.text_token_probs, np.float64)
        timed = [
            {
                "word": w,
                "tokens": t,
                "start": float(jump_t[a]),
                "end": float(jump_t[b]),
                "probability": float(np.mean(probs[a:b])) if b > a else 0.0,
            }
            for w, t, a, b in zip(words, word_tokens, bounds[:-1], bounds[1:])
        ]
        merge_punctuations(timed, _PREPEND, _APPEND)
        return [
            self._word(w["word"], w["start"], w["end"], w["probability"], offset, len(clip)) for w in timed if w["word"]
        ], window

    @staticmethod
    def _word(text: str, start_s: float, end_s: float, p: float, offset: int, n: int) -> Word:
        s = offset + round(start_s * RATE)
        s = min(s, offset + max(n - 1, 0))
        e = max(s + 1, min(offset + round(end_s * RATE), offset + n))
        return Word(text, s, e, float(p))
