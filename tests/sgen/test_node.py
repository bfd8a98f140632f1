"""sgen on the bus (two real zenoh peers): utterance + NEITHER label in, trajectory out;
label-first order; CONSENT ignored; malformed input rejected and counted; the BVH bus
hand-off."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from common import keys
from common.joints import within_limits
from common.messages import Label, SpeechAct, Trajectory, Utterance
from services.sgen.config import Settings
from services.sgen.node import bvh_key, serve
from tests.conftest import wait_matched
from tests.sgen.bvhgen import bvh_text
from tests.sgen.conftest import wait_until

X, Y, Z = np.eye(3)


def utt(uid, x, sr, text):
    return Utterance(
        robot="pepper1",
        utterance_id=uid,
        seq=0,
        text=text,
        t0=1000.0,
        t1=1000.0 + len(x) / sr,
        confidence=0.9,
        sample_rate=sr,
        audio=x,
    )


def lab(uid, label, dur):
    return Label(
        robot="pepper1",
        utterance_id=uid,
        label=label,
        confidence=0.9,
        backend="test",
        latency_ms=2.0,
        t0=1000.0,
        t1=1000.0 + dur,
    )


@pytest.fixture
def node(bus_pair, request):
    a, b = bus_pair
    settings = request.param if hasattr(request, "param") else Settings()
    stop = threading.Event()
    holder = {}
    t = threading.Thread(target=lambda: holder.setdefault("core", serve(settings, a, stop)), daemon=True)
    t.start()
    for stream in (keys.UTTERANCE, keys.LABEL):
        wait_matched(b, keys.key("pepper1", stream))
    yield a, b
    stop.set()
    t.join(5)


def test_utterance_and_label_give_a_trajectory(node, speech, collector):
    a, b = node
    b.subscribe(keys.SGEN_TRAJECTORY, Trajectory, collector)
    wait_matched(a, keys.key("pepper1", keys.SGEN_TRAJECTORY))
    (t1, x1, sr), (t2, x2, _) = speech[0], speech[1]
    b.publish(keys.UTTERANCE, utt("u1", x1, sr, t1))
    b.publish(keys.LABEL, lab("u1", SpeechAct.NEITHER, len(x1) / sr))
    b.publish(keys.LABEL, lab("u2", SpeechAct.UNKNOWN, len(x2) / sr))  # label before its utterance
    b.publish(keys.UTTERANCE, utt("u2", x2, sr, t2))
    b.publish(keys.UTTERANCE, utt("u3", x1, sr, t1))
    b.publish(keys.LABEL, lab("u3", SpeechAct.CONSENT, len(x1) / sr))  # mimic's: ignored
    got = collector.wait_for(2, timeout=20)
    assert sorted(m.utterance_id for m in got) == ["u1", "u2"]
    for m in got:
        x = x1 if m.utterance_id == "u1" else x2
        assert m.source == "sgen" and m.times[0] == 0 and abs(m.times[-1] - len(x) / sr) < 1e-6
        assert within_limits(m.angles) and m.info["generator"] == "embedded" and "seed" in m.info
    # malformed input on both keys is rejected and counted; the service keeps working
    b.session.put(keys.key("pepper1", keys.UTTERANCE), b"\x00garbage")
    b.session.put(keys.key("pepper1", keys.LABEL), b"\x93\x01\x02")
    assert wait_until(lambda: a.snapshot().get("rejected", 0) >= 2)
    assert a.snapshot().get("rejected.asr/utterance") == 1 and a.snapshot().get("rejected.gsd/label") == 1
    b.publish(keys.UTTERANCE, utt("u4", x2, sr, t2))
    b.publish(keys.LABEL, lab("u4", SpeechAct.NEITHER, len(x2) / sr))
    got = collector.wait_for(3, timeout=20)
    assert [m.utterance_id for m in got][-1] == "u4" and len(got) == 3


@pytest.mark.parametrize(
    "node", [Settings(generator="bvh-folder", bvh_timeout_s=10, write_requests=False)], indirect=True
)
def test_bvh_on_the_bus_is_used(node, speech, collector, tmp_path):
    a, b = node
    b.subscribe(keys.SGEN_TRAJECTORY, Trajectory, collector)
    wait_matched(a, keys.key("pepper1", keys.SGEN_TRAJECTORY))
    wait_matched(b, bvh_key("pepper1", "x"))
    b.session.put(bvh_key("pepper1", "g1"), b"not a bvh at all")
    b.session.put(bvh_key("pepper1", "g1"), b"\xff\xfe\x00")
    assert wait_until(lambda: a.snapshot().get("rejected.sgen/bvh", 0) == 2)
    pose = {"Left": (Y, Y), "Right": (Z, Z)}
    b.session.put(bvh_key("pepper1", "g1"), bvh_text([pose] * 120).encode())
    assert wait_until(lambda: a.snapshot().get("received.sgen/bvh", 0) == 1)
    text, x, sr = speech[2]
    b.publish(keys.UTTERANCE, utt("g1", x, sr, text))
    b.publish(keys.LABEL, lab("g1", SpeechAct.NEITHER, len(x) / sr))
    got = collector.wait_for(1, timeout=20)
    assert len(got) == 1 and got[0].info["generator"] == "bvh-folder"
    assert got[0].info["origin"] == bvh_key("pepper1", "g1") and within_limits(got[0].angles)


def test_one_sgen_for_every_robot(endpoint, speech, collector):
    """The GPU host runs one sgen with robot "*" (deploy/hosts/gpu.toml)."""
    from common.bus import Bus, TransportConfig

    text, x, sr = speech[4]
    with (
        Bus(TransportConfig(listen=[endpoint], robot="*"), "sgen") as a,
        Bus(TransportConfig(connect=[endpoint], robot="pepper2"), "test") as b,
    ):
        stop = threading.Event()
        t = threading.Thread(target=serve, args=(Settings(), a, stop), daemon=True)
        t.start()
        try:
            b.subscribe(keys.SGEN_TRAJECTORY, Trajectory, collector)
            wait_matched(b, keys.key("pepper2", keys.LABEL))
            wait_matched(b, keys.key("pepper2", keys.UTTERANCE))
            wait_matched(a, keys.key("pepper2", keys.SGEN_TRAJECTORY))
            u = utt("r2", x, sr, text).model_copy(update={"robot": "pepper2"})
            b.publish(keys.UTTERANCE, u)
            b.publish(keys.LABEL, lab("r2", SpeechAct.NEITHER, len(x) / sr).model_copy(update={"robot": "pepper2"}))
            got = collector.wait_for(1, timeout=20)
            assert len(got) == 1 and got[0].robot == "pepper2" and got[0].utterance_id == "r2"
        finally:
            stop.set()
            t.join(5)
