"""Audio across an ASR restart: held while ASR is gone, re-sent when it is ready again,
and what a too-long outage loses is counted (common.outbox, used by both audio bridges)."""

import threading

import numpy as np

from common import keys
from common.bus import Bus, TransportConfig
from common.messages import AudioChunk, Utterance
from common.outbox import AsrWatch, AudioOutbox, outbox_for
from common.service import StatePublisher
from tests.conftest import Collector, wait_matched

T0 = 1_700_000_000.0


def chunk(seq: int, ms: int = 100) -> AudioChunk:
    t0 = T0 + seq * ms / 1000
    return AudioChunk(robot="pepper1", seq=seq, t0=t0, sample_rate=16000, samples=np.ones(16 * ms, np.int16))


def said(t1: float) -> Utterance:
    return Utterance(robot="pepper1", utterance_id="u", seq=0, text="a sentence", t0=T0, t1=t1, confidence=1.0)


def test_audio_said_while_asr_is_gone_is_re_sent_when_it_is_ready():
    sent: list[AudioChunk] = []
    box = AudioOutbox(sent.append, keep_s=30.0)
    for i in range(10):
        box.put(chunk(i))
    box.on_utterance(said(T0 + 0.65))  # ASR published a sentence ending in chunk 6
    box.asr_gone()  # ... then died while chunks 7-9 were with it
    for i in range(10, 30):
        box.put(chunk(i))
    assert [c.seq for c in sent] == list(range(10)) and box.stats()["held_now"] == 20
    box.asr_ready()
    assert [c.seq for c in sent[10:]] == list(range(6, 30))  # from the sentence's end, in order
    box.put(chunk(30))
    assert sent[-1].seq == 30
    st = box.stats()
    assert (st["chunks_held"], st["chunks_resent"], st["chunks_dropped"], st["asr_outages"]) == (20, 24, 0, 1)


def test_an_outage_longer_than_the_hold_drops_the_oldest_and_counts_it(caplog):
    sent: list[AudioChunk] = []
    box = AudioOutbox(sent.append, keep_s=2.0)
    box.put(chunk(0))
    box.asr_gone()
    for i in range(1, 51):  # 5 s held, 2 s kept
        box.put(chunk(i))
    box.asr_ready()
    resent = [c.seq for c in sent[1:]]
    assert resent == list(range(resent[0], 51)) and len(resent) == 21
    st = box.stats()
    assert st["chunks_dropped"] == 50 - 21 and st["dropped_ms"] == 100 * (50 - 21)
    assert sum("dropping the oldest held audio" in r.message for r in caplog.records) == 1


def test_before_asr_is_ever_seen_chunks_go_out_as_they_come():
    sent: list[AudioChunk] = []
    box = AudioOutbox(sent.append)
    box.asr_ready()  # the first state of an ASR that was never gone changes nothing
    for i in range(3):
        box.put(chunk(i))
    assert [c.seq for c in sent] == [0, 1, 2] and box.stats()["chunks_resent"] == 0


def test_a_restarted_asr_on_the_bus_gets_what_was_said_meanwhile(bus_pair):
    bridge_bus, first_asr = bus_pair
    endpoint = bridge_bus.transport.listen[0]
    box = outbox_for(bridge_bus)
    heard_first, heard_second = Collector(), Collector()
    with AsrWatch(bridge_bus, "pepper1", box):
        first = Bus(TransportConfig(connect=[endpoint]), "asr").__enter__()
        first.announce()
        first.subscribe(keys.AUDIO, AudioChunk, heard_first)
        StatePublisher(first).publish_once()
        wait_matched(bridge_bus, keys.key("pepper1", keys.AUDIO))
        for i in range(5):
            box.put(chunk(i))
        assert len(heard_first.wait_for(5)) == 5
        first.close()  # ASR dies: its token goes
        gone = threading.Event()
        for _ in range(200):
            if box.asr_up is False:
                gone.set()
                break
            threading.Event().wait(0.02)
        assert gone.is_set()
        for i in range(5, 15):
            box.put(chunk(i))
        second = Bus(TransportConfig(connect=[endpoint]), "asr").__enter__()
        try:
            second.announce()  # alive before it has subscribed: nothing is sent yet
            second.subscribe(keys.AUDIO, AudioChunk, heard_second)
            StatePublisher(second).publish_once()  # ready
            got = heard_second.wait_for(15)
        finally:
            second.close()
    assert [c.seq for c in got] == list(range(15))  # nothing published yet: all of it again
    assert box.stats()["chunks_resent"] == 15 and box.stats()["chunks_dropped"] == 0


def test_the_same_asr_back_after_a_lapsed_token_gets_only_what_was_held():
    sent: list[AudioChunk] = []
    box = AudioOutbox(sent.append)
    for i in range(5):
        box.put(chunk(i))
    box.asr_gone()
    for i in range(5, 8):
        box.put(chunk(i))
    box.asr_ready(restarted=False)
    assert [c.seq for c in sent] == list(range(8))  # nothing twice
