"""The streaming core (no bus): 16 kHz audio in, complete timed sentences out.

``StreamingASR.feed(samples, t0)`` takes the next block of mono float32 16 kHz audio
whose first sample was captured at ``t0`` (the audio chunks' clock) and returns the
sentences that became final during this block. Inside:

1. every block is appended to a rolling buffer on an absolute sample timeline, and its
   ``t0`` is kept as an anchor, so sample ``i`` has time ``t0_k + (i - i_k) / 16000``
   with ``k`` the block that holds it (the chunks' clock, exactly);
2. the VAD model scores each 512-sample window and ``Segmenter`` finds speech segments;
3. when a segment pauses (``pause_s`` of silence), Whisper transcribes it at once in a
   worker thread (speculation); if the pause is confirmed (``min_silence_s``) the
   result is used, if speech resumes it is discarded. A pause that comes while a stale
   speculation still runs is deferred and started the moment the worker is free;
4. the words are cut into sentences (services.asr.sentences); a last piece without
   terminal punctuation waits ``hold_s`` for the next segment and is merged with it.
   With ``confirm_s > 0`` (offline transcription) a last sentence ending in "." also
   waits, because Whisper puts a period at the end of every clip: if the next segment
   starts in lower case it continues the sentence (the period is dropped), otherwise
   it stands;
5. each sentence gets [t0, t1] from its word times (plus ``sentence_pad_s``) and the
   int16 samples of exactly that span.

Latency (end of speech -> sentence out), measured in benchmarks/asr_bench.py: the
VAD's silence starts ~0.03 s after the last voiced sample; the end is confirmed
``min_silence_s`` (0.3 s) later, at the first chunk boundary after it (+0..0.1 s with
100 ms chunks); the speculative transcript must be ready by then: it starts at the
pause (0.06 s, service setting) and, with the short Whisper window
(services.asr.transcriber), takes ~0.15 s for a sentence on 2 cores. With
``end_silence_s > 0`` a quiet segment whose speculative transcript is a finished
sentence (terminal punctuation, two words or more, not a politeness tag) ends after
``end_silence_s`` instead, waiting for that transcript at most until the regular end;
it saves ~0.1 s but splits a sentence at any comma pause longer than it, so the
service leaves it off (0) by default.

Politeness tails: a speaker often adds "please" / "thank you" / "for me" after a
short pause ("Can I check your date of birth, ... please?"). Whisper then makes it a
sentence of its own ("Please!"), which would become an utterance and a gesture with
no speech act. A sentence that is only such a tag (``sentences.TAILS``, pure
politeness: "okay?" or "is that alright?" may carry consent and never count) and
starts at most ``tail_gap_s`` after the previous sentence's last word is

- joined to it when that sentence is not out yet (same clip, or held): one sentence,
  "..., please?", with its audio and [t0, t1] covering both (``stats.tails_joined``);
- not published at all when that sentence is already out: the utterance downstream
  already carries the act and the gesture is already under way, and an utterance
  cannot be amended; it is logged and counted (``stats.tails_absorbed``).

Waiting for a possible tail before every sentence would cost every sentence
``tail_gap_s`` of latency for a word that changes no label, so the core never waits
for one.

A jump forward in the chunk clock of more than ``max_gap_s`` (lost chunks, a new
source) closes the segment in progress; a chunk that overlaps the previous one
raises ``ChunkRejected``. ``flush()`` ends the stream (a file's end).
"""

from __future__ import annotations

import bisect
import logging
from concurrent.futures import CancelledError, Future, ThreadPoolExecutor
from concurrent.futures import TimeoutError as FutureTimeout
from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np

from services.asr.audio import to_int16
from services.asr.sentences import (
    Sentence,
    Word,
    attach_tails,
    continues,
    ends_firmly,
    is_tail,
    split_sentences,
)
from services.asr.vad import WINDOW, Segmenter, VadEvent, VadModel

log = logging.getLogger(__name__)
RATE = 16000


class ChunkRejected(ValueError):
    """A block the core refuses (overlapping the previous one); one line."""


class Transcriber(Protocol):
    model_name: str

    def transcribe(self, clip: np.ndarray, offset: int): ...


@dataclass(frozen=True)
class StreamOptions:
    """Knobs of the core (services.asr.config.Settings carries them with docs)."""

    min_silence_s: float = 0.3
    pause_s: float = 0.12
    threshold: float = 0.5
    min_speech_s: float = 0.25
    max_segment_s: float = 20.0
    pad_s: float = 0.2
    sentence_pad_s: float = 0.1
    hold_s: float = 0.8
    confirm_s: float = 0.0
    max_words: int = 40
    max_sentence_s: float = 12.0
    min_confidence: float = 0.0
    max_gap_s: float = 0.5
    speculate: bool = True
    end_silence_s: float = 0.0
    tail_gap_s: float = 0.7


@dataclass(frozen=True)
class HeardSentence:
    text: str
    t0: float
    t1: float
    confidence: float
    language: str
    audio: np.ndarray  #: int16, 16 kHz, the samples of [t0, t1)
    start: int  #: absolute sample index of audio[0]
    end: int  #: one past the last sample


@dataclass
class _Spec:
    start: int
    end: int
    offset: int
    future: Future


@dataclass
class StreamStats:
    audio_s: float = 0.0
    segments: int = 0
    sentences: int = 0
    transcribe_s: float = 0.0
    speculations: int = 0
    speculations_used: int = 0
    speculations_deferred: int = 0
    early_ends: int = 0
    tails_joined: int = 0
    tails_absorbed: int = 0
    gaps: int = 0
    extra: dict = field(default_factory=dict)


class StreamingASR:
    """See the module docstring. Not thread-safe: call from one thread."""

    def __init__(self, transcriber: Transcriber, vad: VadModel, options: StreamOptions = StreamOptions()):
        self.tr, self.vad, self.opt = transcriber, vad, options
        self.seg = Segmenter(
            options.threshold, options.min_silence_s, options.pause_s, options.min_speech_s, options.max_segment_s
        )
        self.stats = StreamStats()
        self._buf = np.zeros(0, np.float32)
        self._buf_start = 0  #: absolute index of _buf[0]
        self._n = 0  #: samples received
        self._vad_pos = 0  #: next window to score
        self._anchor_idx: list[int] = []
        self._anchor_t: list[float] = []
        self._last_end = 0  #: end of the last emitted sentence (no overlap between sentences)
        self._last_words_end: int | None = None  #: its last word's end (tails, see _on_words)
        self._prev_clip_end = 0
        self._tail: list[Word] = []
        self._tail_seen = 0  #: sample index where the held tail's segment ended
        self._tail_provisional = False  #: the tail ends with "." but may go on (confirm_s)
        self._language = ""
        self._spec: _Spec | None = None
        self._running: Future | None = None  #: the last speculative transcription submitted
        self._deferred: VadEvent | None = None  #: a pause waiting for the worker (see _on_event)
        self._pool = ThreadPoolExecutor(1, thread_name_prefix="asr-spec") if options.speculate else None

    # -- clock ------------------------------------------------------------------
    def time_of(self, idx: int) -> float:
        """The chunks' clock at absolute sample ``idx``."""
        if not self._anchor_idx:
            raise RuntimeError("no audio yet")
        k = max(0, bisect.bisect_right(self._anchor_idx, idx) - 1)
        return self._anchor_t[k] + (idx - self._anchor_idx[k]) / RATE

    @property
    def position(self) -> int:
        return self._n

    # -- input ------------------------------------------------------------------
    def feed(self, samples: np.ndarray, t0: float) -> list[HeardSentence]:
        x = np.asarray(samples, np.float32).reshape(-1)
        out: list[HeardSentence] = []
        if self._anchor_idx:
            expected = self.time_of(self._n)
            if t0 < expected - 0.05:
                if expected - t0 < 2.0:
                    raise ChunkRejected(f"chunk at t0={t0:.3f} overlaps audio up to {expected:.3f}")
                log.warning("audio clock went back %.1f s: treating it as a new stream", expected - t0)
                out += self._close_segment()
            elif t0 - expected > self.opt.max_gap_s:
                log.warning("gap of %.2f s in the audio: closing the segment in progress", t0 - expected)
                self.stats.gaps += 1
                out += self._close_segment()
        if x.size == 0:
            return out
        self._anchor_idx.append(self._n)
        self._anchor_t.append(float(t0))
        self._buf = np.concatenate([self._buf, x])
        self._n += x.size
        self.stats.audio_s += x.size / RATE
        n_win = (self._n - self._vad_pos) // WINDOW
        if n_win > 0:
            a = self._vad_pos - self._buf_start
            windows = self._buf[a : a + n_win * WINDOW]
            probs = self.vad.probs(windows)
            events = self.seg.process(probs, self._vad_pos)
            self._vad_pos += n_win * WINDOW
            for ev in events:
                out += self._on_event(ev)
            self._start_deferred()
            out += self._early_end()
        out += self._check_hold()
        self._trim()
        return out

    def flush(self) -> list[HeardSentence]:
        """End of stream: finish the segment in progress and any held sentence."""
        out = self._close_segment()
        if self._tail:
            out += self._emit([Sentence(self._tail)])
            self._tail = []
        return out

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)

    # -- segments ---------------------------------------------------------------
    def _close_segment(self) -> list[HeardSentence]:
        out: list[HeardSentence] = []
        for ev in self.seg.flush(self._n):
            out += self._on_event(ev)
        self.vad.reset()
        self._vad_pos = self._n
        return out

    def _clip_bounds(self, start: int, end: int) -> tuple[int, int]:
        pad = int(self.opt.pad_s * RATE)
        s = max(start - pad, self._prev_clip_end, self._buf_start)
        e = min(end + self.seg.pause, self._n)
        return s, max(e, s)

    def _on_event(self, ev: VadEvent) -> list[HeardSentence]:
        if ev.kind == "pause" and self._pool is not None:
            self._cancel_spec()
            if self._running is not None and not self._running.done():
                self.stats.speculations_deferred += 1  # a stale one still runs: start when it ends
                self._deferred = ev
                return []
            self._speculate(ev)
            return []
        if ev.kind == "resume":
            self._cancel_spec()
            return []
        if ev.kind != "end":
            return []
        self._deferred = None
        s, e = self._clip_bounds(ev.start, ev.end)
        spec, self._spec = self._spec, None
        if spec is not None and (spec.start, spec.end, spec.offset) == (ev.start, ev.end, s):
            transcript = spec.future.result()
            self.stats.speculations_used += 1
        else:
            if spec is not None:
                spec.future.cancel()
            clip = self._buf[s - self._buf_start : e - self._buf_start]
            transcript = self.tr.transcribe(clip, s)
        self._prev_clip_end = ev.end
        self.stats.segments += 1
        self.stats.transcribe_s += transcript.seconds
        if transcript.language:
            self._language = transcript.language
        return self._on_words(self._clamp(transcript.words, ev.start, ev.end), e)

    def _speculate(self, ev: VadEvent) -> None:
        s, e = self._clip_bounds(ev.start, ev.end)
        clip = self._buf[s - self._buf_start : e - self._buf_start].copy()
        assert self._pool is not None  # speculation runs only with its pool
        self._running = self._pool.submit(self.tr.transcribe, clip, s)
        self._spec = _Spec(ev.start, ev.end, s, self._running)
        self.stats.speculations += 1

    def _start_deferred(self) -> None:
        """Start the speculation a pause had to defer, once the stale one is done."""
        if self._deferred is not None and self._running is not None and self._running.done():
            ev, self._deferred = self._deferred, None
            self._speculate(ev)

    def _early_end(self) -> list[HeardSentence]:
        """End the quiet segment after ``end_silence_s`` instead of ``min_silence_s`` when
        its speculative transcript ends a sentence (waits for the transcript at most
        until the regular end would come)."""
        sp, need = self._spec, int(self.opt.end_silence_s * RATE)
        if need <= 0 or sp is None or not self.seg.in_speech:
            return []
        silence = self.seg.silence(self._vad_pos)
        if silence < need:
            return []
        try:
            words = sp.future.result(timeout=max(0.0, (self.seg.min_silence - silence) / RATE)).words
        except (FutureTimeout, CancelledError):
            return []
        if not ends_firmly(words, self.opt.max_words, self.opt.max_sentence_s):
            return []
        ev = self.seg.end_now()
        if ev is None or (ev.start, ev.end) != (sp.start, sp.end):
            return [] if ev is None else self._on_event(ev)
        self.stats.early_ends += 1
        return self._on_event(ev)

    def _clamp(self, words: list[Word], start: int, end: int) -> list[Word]:
        """Keep word times within the VAD segment (plus a small margin): Whisper tends to
        start the first word at the clip's start, inside the padding."""
        lo, hi = start - int(0.05 * RATE), end + int(0.05 * RATE)
        out = []
        for w in words:
            s = min(max(w.start, lo), hi - 1)
            out.append(replace(w, start=s, end=max(s + 1, min(w.end, hi))))
        return out

    def _cancel_spec(self) -> None:
        self._deferred = None
        if self._spec is not None:
            self._spec.future.cancel()
            self._spec = None

    # -- sentences --------------------------------------------------------------
    def _on_words(self, words: list[Word], seen_to: int) -> list[HeardSentence]:
        out: list[HeardSentence] = []
        tail = self._tail
        gap = int(self.opt.tail_gap_s * RATE)
        first = split_sentences(words[:8])[:1]
        politeness = bool(first) and is_tail(first[0].text)
        if tail and self._tail_provisional:
            if words and continues(words[0].text):  # "...Americans." + "ask not" -> one sentence
                tail = tail[:-1] + [replace(tail[-1], text=tail[-1].text.rstrip().rstrip("."))]
            elif not (politeness and first[0].start - tail[-1].end <= gap):
                out += self._emit([Sentence(tail)])
                tail = []
        self._tail, self._tail_provisional = [], False
        sentences = split_sentences(tail + words, self.opt.max_words, self.opt.max_sentence_s)
        if gap > 0:
            n = len(sentences)
            sentences = attach_tails(sentences, gap)
            self.stats.tails_joined += n - len(sentences)
            if (
                sentences
                and not tail
                and not out
                and self._last_words_end is not None
                and is_tail(sentences[0].text)
                and sentences[0].start - self._last_words_end <= gap
            ):
                # the sentence it closes is already out: no utterance of its own
                dropped = sentences.pop(0)
                self._last_words_end = dropped.end
                self.stats.tails_absorbed += 1
                log.debug("politeness tail %r absorbed into the sentence before it (already published)", dropped.text)
        if sentences:
            last = sentences[-1]
            if not last.is_complete() and self.opt.hold_s > 0:
                self._tail = sentences.pop().words
            elif self.opt.confirm_s > 0 and last.words[-1].text.rstrip().endswith("."):
                self._tail, self._tail_provisional = sentences.pop().words, True
            self._tail_seen = seen_to
        return out + self._emit(sentences)

    def _check_hold(self) -> list[HeardSentence]:
        if not self._tail or self.seg.in_speech:
            return []
        # an unfinished sentence waits at least as long as a finished-looking one
        wait = self.opt.confirm_s if self._tail_provisional else max(self.opt.hold_s, self.opt.confirm_s)
        if self._n - self._tail_seen < int(wait * RATE):
            return []
        tail, self._tail, self._tail_provisional = self._tail, [], False
        return self._emit([Sentence(tail)])

    def _emit(self, sentences: list[Sentence]) -> list[HeardSentence]:
        out: list[HeardSentence] = []
        pad = int(self.opt.sentence_pad_s * RATE)
        for i, snt in enumerate(sentences):
            if not snt.words or not snt.text or snt.confidence < self.opt.min_confidence:
                continue
            s = max(snt.start - pad, self._last_end, self._buf_start)
            e = snt.end + pad
            if i + 1 < len(sentences):  # do not run into the next sentence
                e = min(e, (snt.end + sentences[i + 1].start) // 2)
            e = max(min(e, self._n), s + 1)
            audio = to_int16(self._buf[s - self._buf_start : e - self._buf_start])
            out.append(
                HeardSentence(
                    snt.text, self.time_of(s), self.time_of(e), snt.confidence, self._language or "en", audio, s, e
                )
            )
            self._last_end, self._last_words_end = e, snt.end
            self.stats.sentences += 1
        return out

    def _trim(self) -> None:
        keep = self._n - int(1.0 * RATE)
        for idx in (
            self.seg.start,
            self._spec.offset if self._spec else None,
            self._tail[0].start if self._tail else None,
        ):
            if idx is not None:
                keep = min(keep, idx - int(self.opt.pad_s * RATE) - int(self.opt.sentence_pad_s * RATE))
        keep = max(self._buf_start, min(keep, self._vad_pos))
        if keep - self._buf_start > 10 * RATE:
            self._buf = self._buf[keep - self._buf_start :].copy()
            self._buf_start = keep
            k = max(0, bisect.bisect_right(self._anchor_idx, keep) - 1)
            del self._anchor_idx[:k], self._anchor_t[:k]
