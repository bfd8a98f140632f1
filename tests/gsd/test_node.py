"""The service on a real bus (two zenoh peers on 127.0.0.1): utterances in, labels out,
malformed and wordless utterances rejected and counted, the service keeps running."""

from __future__ import annotations

import threading
import time

import pytest

from common import keys
from common.codec import encode
from common.messages import Label, Utterance
from services.gsd.config import Settings
from services.gsd.core import Rejected, label_for
from services.gsd.node import run
from tests.conftest import wait_matched

T0 = 1_765_700_000.0


def utt(i: int, text: str, robot: str = "pepper1") -> Utterance:
    return Utterance(
        robot=robot,
        utterance_id=f"{robot}-u{i}",
        seq=i,
        text=text,
        t0=T0 + i,
        t1=T0 + i + 1.5,
        confidence=0.9,
        stamp=T0 + i + 1.6,
    )


def test_label_copies_the_utterance_fields(embedded):
    u = utt(3, "Lie back on the couch.")
    lab = label_for(embedded, u)
    assert (lab.label.value, lab.backend, lab.model) == ("INSTRUCTION", "embedded", embedded.model)
    assert (lab.t0, lab.t1, lab.text, lab.utterance_stamp, lab.utterance_id) == (
        u.t0,
        u.t1,
        u.text,
        u.stamp,
        u.utterance_id,
    )
    assert lab.latency_ms >= 0 and lab.robot == "pepper1"
    with pytest.raises(Rejected, match="no words"):
        label_for(embedded, utt(4, " ... ?"))


def start(settings: Settings, bus, backend=None):
    stop = threading.Event()
    t = threading.Thread(target=run, args=(settings, bus, stop, backend), daemon=True)
    t.start()
    return stop, t


def test_service_labels_utterances_and_rejects_bad_ones(bus_pair, collector, embedded):
    a, b = bus_pair
    stop, worker = start(Settings(state_period_s=0.2), a, embedded)
    b.subscribe(keys.LABEL, Label, collector)
    try:
        wait_matched(b, keys.key("pepper1", keys.UTTERANCE))
        b.publish_raw(keys.key("pepper1", keys.UTTERANCE), b"\x93not a message")
        wrong_t = Utterance.model_construct(
            robot="pepper1",
            utterance_id="bad",
            seq=0,
            text="hi",
            t0=T0 + 5,
            t1=T0,
            language="en",
            confidence=0.5,
            sample_rate=16000,
            model="",
            schema_version=1,
            stamp=T0,
        )
        wrong_t = encode(wrong_t)
        b.publish_raw(keys.key("pepper1", keys.UTTERANCE), wrong_t)
        b.publish(keys.UTTERANCE, utt(0, "..."))
        sent = [
            utt(1, "May I take a look at that rash?"),
            utt(2, "Breathe in slowly through your nose."),
            utt(3, "How long have you had the cough?"),
        ]
        for u in sent:
            b.publish(keys.UTTERANCE, u)
        got = collector.wait_for(3)
        deadline = time.monotonic() + 5
        while a.snapshot().get("rejected", 0) < 3 and time.monotonic() < deadline:
            threading.Event().wait(0.02)
    finally:
        stop.set()
        worker.join(timeout=5)
    assert [g.utterance_id for g in got] == [u.utterance_id for u in sent]
    assert [g.label.value for g in got] == ["CONSENT", "INSTRUCTION", "NEITHER"]
    assert all(
        g.t0 == u.t0 and g.t1 == u.t1 and g.text == u.text and g.utterance_stamp == u.stamp for g, u in zip(got, sent)
    )
    counters = a.snapshot()
    assert counters["rejected"] == 3 and counters["rejected.asr/utterance"] == 3
    assert counters["published.gsd/label"] == 3


def test_all_robots_mode_answers_each_robot_on_its_own_key(endpoint, embedded):
    from common.bus import Bus, TransportConfig

    svc = Bus(TransportConfig(listen=[endpoint], robot="pepper1"), "gsd")
    cli = Bus(TransportConfig(connect=[endpoint], robot="pepper2"), "test")
    from tests.conftest import Collector

    got = Collector()
    with svc, cli:
        stop, worker = start(Settings(all_robots=True), svc, embedded)
        cli.subscribe(keys.LABEL, Label, got, robot="*")
        try:
            wait_matched(cli, keys.key("pepper2", keys.UTTERANCE))
            cli.publish(keys.UTTERANCE, utt(1, "Cough for me.", robot="pepper2"))
            cli.publish(keys.UTTERANCE, utt(2, "Can I examine you?", robot="robot-b"))
            labels = got.wait_for(2)
        finally:
            stop.set()
            worker.join(timeout=5)
    assert sorted((lab.robot, lab.label.value) for lab in labels) == [
        ("pepper2", "INSTRUCTION"),
        ("robot-b", "CONSENT"),
    ]


@pytest.mark.slow
def test_service_with_the_default_embedded_backend(bus_pair, collector):
    a, b = bus_pair
    stop, worker = start(Settings(), a)  # embedded: the model loads in run()
    b.subscribe(keys.LABEL, Label, collector)
    try:
        wait_matched(b, keys.key("pepper1", keys.UTTERANCE), timeout=30)
        b.publish(keys.UTTERANCE, utt(1, "Could you lie down for me, please?"))
        got = collector.wait_for(1, timeout=30)
    finally:
        stop.set()
        worker.join(timeout=5)
    assert got[0].label.value == "INSTRUCTION" and got[0].backend == "embedded"
    assert "-finetuned-int8:" in got[0].model


class Recorder:
    """Records what the node hands a backend (the context above all)."""

    name = "recorder"
    model = "recorder"

    def __init__(self) -> None:
        self.calls: list[tuple[str, str]] = []

    def classify(self, text: str, context: str = ""):
        from services.gsd.backend import Prediction

        self.calls.append((text, context))
        return Prediction("NEITHER", 0.9, self.name, self.model)


def test_the_previous_sentence_of_the_same_robot_is_the_context_within_the_gap() -> None:
    from services.gsd.node import GsdNode

    class NoBus:
        def publish(self, *a, **k) -> None: ...

        def reject(self, *a, **k) -> None: ...

    rec = Recorder()
    node = GsdNode(Settings(context_max_gap_s=5.0), NoBus(), rec)  # type: ignore[arg-type]
    first = utt(0, "Lift this arm for me.")
    node.handle(first)
    node.handle(utt(1, "Yes, the other one too.", robot="pepper2"))  # another robot: its own history
    node.handle(utt(1, "Yes, the other one too."))  # begins before the first ended: overlapping speech, no context
    late = Utterance(
        robot="pepper1",
        utterance_id="late",
        seq=9,
        text="And how is your sleep?",
        t0=T0 + 60,
        t1=T0 + 62,
        confidence=0.9,
        stamp=T0 + 62,
    )
    node.handle(late)
    assert rec.calls[0] == ("Lift this arm for me.", "")
    assert rec.calls[1] == ("Yes, the other one too.", "")
    assert rec.calls[2] == ("Yes, the other one too.", "")
    assert rec.calls[3] == ("And how is your sleep?", "")  # 58 s after: past the gap
    gap_ok = Utterance(
        robot="pepper3", utterance_id="a", seq=0, text="Lift this arm.", t0=T0, t1=T0 + 1, confidence=0.9, stamp=T0 + 1
    )
    node.handle(gap_ok)
    node.handle(gap_ok.model_copy(update={"utterance_id": "b", "text": "Now the other.", "t0": T0 + 3, "t1": T0 + 4}))
    assert rec.calls[-1] == ("Now the other.", "Lift this arm.")
