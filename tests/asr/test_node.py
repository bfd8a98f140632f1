"""Bus tests with two real zenoh peers: AudioChunks in, Utterances out; bad chunks counted."""

from __future__ import annotations

import re
import threading
import time

import numpy as np
import pytest

from common import keys
from common.codec import decode, encode
from common.messages import AudioChunk, ServiceState, Utterance
from services.asr.audio import StreamResampler, to_int16
from services.asr.config import Settings
from services.asr.node import run
from tests.asr.conftest import similarity
from tests.conftest import wait_matched

T0 = 1_765_700_000.0


def chunks_48k(x16: np.ndarray, start: float, chunk_s: float = 0.1):
    """The 16 kHz speech as a 48 kHz microphone would send it."""
    from services.asr.audio import resample

    x = resample(x16, 16000, 48000)
    step = int(48000 * chunk_s)
    for seq, i in enumerate(range(0, len(x), step)):
        yield AudioChunk(
            robot="pepper1",
            seq=seq,
            t0=start + i / 48000,
            sample_rate=48000,
            samples=to_int16(x[i : i + step]),
            source="mic",
        )


@pytest.mark.slow
def test_chunks_in_utterances_out_and_bad_chunks_rejected(bus_pair, collector, clinic_speech):
    a, b = bus_pair
    stop = threading.Event()
    settings = Settings(state_period_s=0.2)
    worker = threading.Thread(target=run, args=(settings, a, stop), daemon=True)
    worker.start()
    b.subscribe(keys.UTTERANCE, Utterance, collector)
    states: list[ServiceState] = []
    b.subscribe_raw(
        keys.state_key("pepper1", a.service), lambda smp: states.append(decode(smp.payload.to_bytes(), ServiceState))
    )
    try:
        wait_matched(b, keys.key("pepper1", keys.AUDIO), timeout=30)
        # three bad ones first: undecodable bytes, NaN floats, a clipped block
        b.publish_raw(keys.key("pepper1", keys.AUDIO), b"\x93not a message")
        nan = AudioChunk.model_construct(
            robot="pepper1",
            seq=0,
            t0=T0 - 1,
            sample_rate=16000,
            samples=np.full(1600, np.nan, np.float32),
            source="mic",
            schema_version=1,
            stamp=time.time(),
        )
        b.publish_raw(keys.key("pepper1", keys.AUDIO), encode(nan))
        loud = np.where(np.arange(1600) % 2, 32767, -32768).astype(np.int16)
        b.publish(keys.AUDIO, AudioChunk(robot="pepper1", seq=0, t0=T0 - 1, sample_rate=16000, samples=loud))
        sent = list(chunks_48k(clinic_speech.samples, T0))
        for chunk in sent:
            b.publish(keys.AUDIO, chunk)
        got = collector.wait_for(5, timeout=60)
        deadline = time.monotonic() + 5  # a state published after the fifth sentence
        while time.monotonic() < deadline and not (
            states and states[-1].counters.get("published.asr/utterance", 0) >= 5
        ):
            stop.wait(0.05)
    finally:
        stop.set()
        worker.join(timeout=10)
    assert len(got) == 5, [u.text for u in got]
    assert [u.seq for u in got] == [0, 1, 2, 3, 4]
    assert len({u.utterance_id for u in got}) == 5
    assert all(re.fullmatch(r"pepper1-\d{13}-\d{4}", u.utterance_id) for u in got)
    for u, ref, (s0, s1) in zip(got, clinic_speech.sentences, clinic_speech.spans):
        assert similarity(u.text, ref) >= 0.6, (u.text, ref)
        assert s0 - 0.45 <= u.t0 - T0 and u.t1 - T0 <= s1 + 0.45  # the chunks' clock
        assert u.sample_rate == 16000 and u.audio.dtype == np.int16
        assert abs(len(u.audio) - (u.t1 - u.t0) * 16000) <= 2
        assert u.model == "tiny.en" and u.language == "en" and 0 <= u.confidence <= 1
    last = states[-1]
    assert last.service == a.service and last.counters.get("rejected") == 3 and "clipped" in last.last_reject
    assert last.info["model"] == "tiny.en" and last.info["pepper1"]["segments"] >= 5
    counters = a.snapshot()
    assert counters["rejected.audio/chunk"] == 3
    assert counters["published.asr/utterance"] == 5
    assert counters["received.audio/chunk"] == len(sent) + 1  # + the clipped one, decoded then refused


def test_stream_resampler_is_used_per_chunk_rate():
    rs = StreamResampler()
    assert len(rs(np.zeros(4800, np.float32), 48000)) <= 1600
    assert len(rs(np.zeros(1600, np.float32), 16000)) == 1600


@pytest.mark.slow
def test_sentence_in_progress_is_finished_when_the_source_stops(bus_pair, collector, clinic_speech, tiny):
    from services.asr.node import IDLE_FLUSH_S, AsrNode

    a, b = bus_pair
    b.subscribe(keys.UTTERANCE, Utterance, collector)
    wait_matched(a, keys.key("pepper1", keys.UTTERANCE))
    node = AsrNode(Settings(), a, tiny)
    s0, s1 = clinic_speech.spans[0]
    x = clinic_speech.samples[: int((s1 - 0.05) * 16000)]  # the source stops inside the sentence
    for seq, i in enumerate(range(0, len(x), 1600)):
        node.process(
            AudioChunk(
                robot="pepper1", seq=seq, t0=T0 + i / 16000, sample_rate=16000, samples=to_int16(x[i : i + 1600])
            )
        )
    assert collector.items == []
    node.streams["pepper1"].last_audio -= IDLE_FLUSH_S + 0.1
    node.flush_idle()
    got = collector.wait_for(1)
    node.close()
    assert len(got) == 1 and similarity(got[0].text, clinic_speech.sentences[0]) >= 0.5
    assert got[0].t1 <= T0 + len(x) / 16000 + 1e-6
