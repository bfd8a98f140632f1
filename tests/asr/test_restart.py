"""kill -9 of a real asr process while the audio bridge streams speech in real time: the
bridge's outbox (common.outbox) holds what is said during the outage and re-sends it,
with the sentence that was being heard, to the restarted asr; every sentence is then
transcribed exactly once, none lost and none twice (back after 1 s, and after 25 s, when
the rest of the speech was said with no asr at all)."""

from __future__ import annotations

import shutil
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

from apps.bridges.audio import publish_file
from common import keys
from common.bus import Bus, TransportConfig
from common.codec import decode
from common.messages import ServiceState, Utterance
from common.presence import alive_services
from tests import restart_rig as rig
from tests.asr.conftest import RATE, espeak, own_sentences, similarity
from tests.conftest import Collector, free_port

SENTENCES = own_sentences()[:8]
GAP_S = 1.0

pytestmark = pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="espeak-ng is not installed")


@pytest.fixture(scope="module")
def speech(tmp_path_factory) -> tuple[np.ndarray, list[tuple[float, float]]]:
    """The eight sentences with GAP_S of silence around each (float32 16 kHz), and where each lies."""
    d = tmp_path_factory.mktemp("speech")
    gap = np.zeros(int(GAP_S * RATE), np.float32)
    parts, spans, t = [gap], [], GAP_S
    for i, s in enumerate(SENTENCES):
        x = espeak(s, d / f"s{i}.wav")
        parts += [x, gap]
        spans.append((t, t + len(x) / RATE))
        t += len(x) / RATE + GAP_S
    return np.concatenate(parts), spans


@pytest.mark.slow
@pytest.mark.parametrize("down_s", [1.0, 25.0])
def test_kill_9_of_asr_while_the_bridge_streams_transcribes_each_sentence_once(tmp_path, speech, down_s):
    samples, spans = speech
    ep = f"tcp/127.0.0.1:{free_port()}"
    procs: list[subprocess.Popen] = []
    stop = threading.Event()
    result: dict = {}
    bridge_thread = None
    try:
        with (
            Bus(TransportConfig(mode="router", listen=[ep]), "test") as hub,
            Bus(TransportConfig(mode="client", connect=[ep]), "bridge") as bridge,
        ):
            utts = Collector()
            states: list[ServiceState] = []
            hub.subscribe(keys.UTTERANCE, Utterance, utts)
            hub.subscribe_raw(
                keys.state_key("pepper1", "asr"), lambda s: states.append(decode(s.payload.to_bytes(), ServiceState))
            )
            procs.append(rig.start("asr", ep, tmp_path / "asr1.log", ["state_period_s=0.5"]))
            assert rig.wait(lambda: "asr" in alive_services(hub, 0.5).get("pepper1", {}) and states, 90), rig.tails(
                tmp_path
            )

            def stream() -> None:
                result.update(publish_file(bridge, "speech.wav", "pepper1", stop=stop, samples=samples, wait_s=10))

            bridge_thread = threading.Thread(target=stream, name="bridge", daemon=True)
            bridge_thread.start()
            # the first sentence is out: kill it mid-speech
            assert rig.wait(lambda: utts.items, 60), rig.tails(tmp_path)
            procs[-1].send_signal(signal.SIGKILL)
            procs[-1].wait(10)
            t_kill = time.time()
            first_run = {u.utterance_id for u in utts.items}
            time.sleep(down_s)  # the outage itself, not a wait for a result
            n_states = len(states)
            procs.append(rig.start("asr", ep, tmp_path / "asr2.log", ["state_period_s=0.5"]))
            assert rig.wait(lambda: len(states) > n_states, 90), rig.tails(tmp_path)
            t_back = time.time()
            bridge_thread.join(60)
            assert result, "the bridge did not finish"
            assert rig.wait(lambda: len(utts.items) >= len(SENTENCES), 90), (
                [u.text for u in utts.items],
                rig.tails(tmp_path),
            )
            # a second transcription of any sentence would come with the last: wait until the
            # restarted asr has flushed its last sentence and has nothing left in its queue
            assert rig.wait(lambda: states[-1].info.get("queue", 1) == 0 if states else False, 30), states[-1:]
            time.sleep(1.0)  # margin: nothing more is expected
            got = list(utts.items)
    finally:
        stop.set()
        if bridge_thread is not None:
            bridge_thread.join(10)
        rig.stop(procs)
    start = result["start"]
    kill_at, back_at = t_kill - start, t_back - start
    said_down = [i for i, (s0, s1) in enumerate(spans) if s1 > kill_at and s0 < back_at]
    print({"down_s": down_s, "kill_at": round(kill_at, 2), "back_at": round(back_at, 2), "outbox": result["outbox"]})
    print([(u.utterance_id[-4:], round(u.t0 - start, 2), round(u.t1 - start, 2), u.text) for u in got])
    assert said_down, "sentences must be said while asr is down"
    heard: dict[int, list[Utterance]] = {i: [] for i in range(len(spans))}
    for u in got:
        over = [i for i, (s0, s1) in enumerate(spans) if u.t0 - start < s1 and u.t1 - start > s0]
        assert len(over) == 1, (u.text, u.t0 - start, u.t1 - start)  # one sentence, no noise or a merge
        heard[over[0]].append(u)
    assert all(len(v) == 1 for v in heard.values()), {i: [u.text for u in v] for i, v in heard.items()}
    for i, (u,) in heard.items():
        assert similarity(u.text, SENTENCES[i]) >= 0.6, (u.text, SENTENCES[i])
        if i in said_down:  # said while asr was down: heard by the restarted one, from the held audio
            assert u.utterance_id not in first_run
    box = result["outbox"]
    assert box["asr_outages"] == 1 and box["chunks_resent"] > 0 and box["chunks_dropped"] == 0, box
