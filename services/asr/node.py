"""asr node: audio chunks in, one utterance per spoken sentence out.

CONTRACT
--------
Reads   ``medgest/<robot>/audio/chunk``    common.messages.AudioChunk
        mono PCM, int16 (preferred) or float32 in [-1, 1], 8-48 kHz, at most 10 s a
        chunk (common.messages; resampled to 16 kHz, filter state kept per robot); ``t0`` = capture time of the first
        sample on the capture host's clock (the camera frames' clock).
Writes  ``medgest/<robot>/asr/utterance`` common.messages.Utterance, one per sentence,
        published as soon as the sentence is final (the VAD saw ``min_silence_s`` of
        silence after it; an unfinished sentence waits up to ``hold_s`` to be merged;
        a clip that is only a politeness tag such as "please" right after a sentence
        is joined to it, or not published when that sentence is already out, see
        services/asr/stream.py):
          utterance_id  f"{robot}-{run_start_ms}-{seq:04d}", unique and stable per run
          seq           0, 1, 2 ... per robot and run (a gap means a lost message)
          text          the sentence (Whisper's words, punctuation kept)
          t0, t1        start / end of the sentence on the AUDIO CHUNKS' clock:
                        chunk.t0 + sample offset / 16000 of its first sample and of the
                        sample after its last (word times plus ``sentence_pad_s``)
          language      the spoken language, confidence = mean word probability [0, 1]
          model         the Whisper model's name (tiny.en, base or a directory name)
          audio         **the sentence's own audio, payload mode**: int16 mono at
                        ``sample_rate`` = 16000, exactly the samples of [t0, t1), so
                        sgen needs no second fetch (about 32 kB per second of speech)
        ``medgest/<robot>/state/asr``         common.messages.ServiceState every
        ``state_period_s``: counters (received/published/rejected..., busy_max_ms: the
        longest one chunk kept the worker) and info
        (model, vad, audio seconds, segments, transcription seconds, queue depth).
Rejects (logged, counted in bus.counters['rejected'], the service keeps running):
        undecodable / invalid chunks and NaN or inf float samples (at decode, common.bus);
        clipped chunks (more than ``max_clipped_fraction`` at full scale); chunks that
        overlap the previous one in time; chunks beyond the ``queue_chunks`` backlog.
        Silence and noise without speech publish nothing.
Settings  services.asr.config.Settings (table [asr]): model=tiny.en, device=cpu,
        compute_type=int8, window_s=10 (short Whisper window), beam_size=1, vad=silero,
        min_silence_s=0.3, pause_s=0.06, end_silence_s=0 (off), hold_s=0.8,
        tail_gap_s=0.7, confirm_s=0 (no wait for sentences that end in "."),
        max_segment_s=20, speculate=true, ... (each field documented in
        services/asr/config.py). A GPU host: model=<CTranslate2 dir>, device=cuda,
        compute_type=float16 (window_s=0 there: decoding is fast, keep Whisper's full
        window); without a CUDA GPU the service exits 2 with one line.
The model loads in ``run()`` (never at import), from disk only. When no audio has come
for ``IDLE_FLUSH_S`` (1 s) the sentence in progress is finished (the source stopped).
"""

from __future__ import annotations

import logging
import queue
import threading
import time

from common import keys
from common.bus import Bus
from common.messages import AudioChunk, Utterance
from common.service import StatePublisher, from_queue, work
from services.asr.audio import StreamResampler, check_chunk, to_float
from services.asr.config import Settings
from services.asr.models import ModelError
from services.asr.stream import ChunkRejected, HeardSentence, StreamingASR
from services.asr.transcriber import WhisperTranscriber
from services.asr.vad import make_vad

log = logging.getLogger(__name__)
IDLE_FLUSH_S = 1.0


class _RobotStream:
    """Per-robot state: core, resampler, sequence numbers."""

    def __init__(self, robot: str, core: StreamingASR, run_start_ms: int):
        self.robot, self.core, self.run_start_ms = robot, core, run_start_ms
        self.resampler = StreamResampler()
        self.seq = 0
        self.last_chunk_seq: int | None = None
        self.last_audio = time.monotonic()
        self.pending = False  #: audio fed since the last flush

    def utterance(self, s: HeardSentence, model: str) -> Utterance:
        msg = Utterance(
            robot=self.robot,
            utterance_id=f"{self.robot}-{self.run_start_ms}-{self.seq:04d}",
            seq=self.seq,
            text=s.text[:4000],
            t0=s.t0,
            t1=s.t1,
            language=s.language,
            confidence=s.confidence,
            sample_rate=16000,
            audio=s.audio,
            model=model,
        )
        self.seq += 1
        return msg


class AsrNode:
    """The bus adapter: a queue between the zenoh callback and one worker (this thread)."""

    def __init__(self, settings: Settings, bus: Bus, transcriber: WhisperTranscriber):
        self.settings, self.bus, self.tr = settings, bus, transcriber
        self.run_start_ms = int(time.time() * 1000)
        self.queue: queue.Queue[AudioChunk] = queue.Queue(maxsize=settings.queue_chunks)
        self.streams: dict[str, _RobotStream] = {}
        self.audio_gaps = 0

    def on_chunk(self, chunk: AudioChunk) -> None:
        """zenoh callback: vet and enqueue (no model work here)."""
        reason = check_chunk(chunk.samples, self.settings.max_clipped_fraction)
        if reason is not None:
            self.bus.reject(keys.AUDIO, reason)
            return
        try:
            self.queue.put_nowait(chunk)
        except queue.Full:
            self.bus.reject(keys.AUDIO, f"backlog of {self.settings.queue_chunks} chunks full")

    def _stream(self, robot: str) -> _RobotStream:
        st = self.streams.get(robot)
        if st is None:
            core = StreamingASR(self.tr, make_vad(self.settings.vad), self.settings.stream_options())
            st = self.streams[robot] = _RobotStream(robot, core, self.run_start_ms)
        return st

    def process(self, chunk: AudioChunk) -> None:
        st = self._stream(chunk.robot)
        if st.last_chunk_seq is not None and chunk.seq != st.last_chunk_seq + 1:
            self.audio_gaps += 1
        st.last_chunk_seq = chunk.seq
        x = st.resampler(to_float(chunk.samples), chunk.sample_rate)
        try:
            heard = st.core.feed(x, chunk.t0)
        except ChunkRejected as exc:
            self.bus.reject(keys.AUDIO, str(exc))
            return
        st.last_audio, st.pending = time.monotonic(), True
        self._publish(st, heard)

    def _publish(self, st: _RobotStream, heard: list[HeardSentence]) -> None:
        for s in heard:
            msg = st.utterance(s, self.tr.model_name)
            self.bus.publish(keys.UTTERANCE, msg)
            log.info("utterance %s [%.2f, %.2f] conf %.2f", msg.utterance_id, msg.t0, msg.t1, msg.confidence)
            log.debug("utterance %s text: %s", msg.utterance_id, msg.text)  # clinical text: DEBUG only

    def flush_idle(self) -> None:
        now = time.monotonic()
        for st in self.streams.values():
            if st.pending and now - st.last_audio > IDLE_FLUSH_S:
                st.pending = False
                self._publish(st, st.core.flush())

    def info(self) -> dict:
        info: dict = {
            "model": self.tr.model_name,
            "vad": self.settings.vad,
            "queue": self.queue.qsize(),
            "audio_gaps": self.audio_gaps,
        }
        for robot, st in self.streams.items():
            s = st.core.stats
            info[robot] = {
                "audio_s": round(s.audio_s, 2),
                "segments": s.segments,
                "sentences": s.sentences,
                "transcribe_s": round(s.transcribe_s, 2),
                "speculations": s.speculations,
                "speculations_used": s.speculations_used,
                "speculations_deferred": s.speculations_deferred,
                "early_ends": s.early_ends,
                "tails_joined": s.tails_joined,
                "tails_absorbed": s.tails_absorbed,
                "clock_gaps": s.gaps,
            }
        return info

    def loop(self, stop: threading.Event) -> None:
        work(
            from_queue(self.queue),
            self.process,
            self.bus,
            stop,
            describe=lambda c: f"processing a chunk from {c.robot}",
            logger=log,
            idle=self.flush_idle,
            poll_s=0.05,
        )

    def close(self) -> None:
        for st in self.streams.values():
            st.core.close()


def run(settings: Settings, bus: Bus, stop: threading.Event) -> None:
    """Load the model, subscribe to audio, publish sentences until ``stop``."""
    try:
        transcriber = WhisperTranscriber(**settings.transcriber_kwargs())
    except (ModelError, ValueError) as exc:
        log.error("cannot load the model: %s", exc)
        raise SystemExit(2) from None
    transcriber.warm_up()
    node = AsrNode(settings, bus, transcriber)
    bus.subscribe(keys.AUDIO, AudioChunk, node.on_chunk)
    StatePublisher(bus, settings.state_period_s, extra=node.info).start(stop)
    log.info("asr ready: model %s, vad %s, robot %s", transcriber.model_name, settings.vad, bus.robot)
    try:
        node.loop(stop)
    finally:
        node.close()
