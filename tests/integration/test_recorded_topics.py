"""Recorded-topic tests: committed MCAP recordings replayed into real service
processes (made from a demo run on our own sentences; see recordings/make_recordings.py)."""

from __future__ import annotations

import difflib

import numpy as np
import pytest

from common import keys
from common.codec import decode
from common.joints import LOWER, UPPER
from common.messages import Label, Outcome, ServiceState, Trajectory, Utterance
from common.recording import read
from tests.conftest import Collector, wait_matched
from tests.integration.conftest import RECORDINGS

UTT = keys.key("pepper1", keys.UTTERANCE)
LABEL = keys.key("pepper1", keys.LABEL)


def recorded(name: str, key: str):
    return [decode(m.payload) for m in read(RECORDINGS / name, [key])]


def test_gsd_labels_every_recorded_utterance(harness):
    utts = recorded("utterances.mcap", UTT)
    labels = Collector()
    harness.bus.subscribe(keys.LABEL, Label, labels)
    harness.start("gsd")
    wait_matched(harness.bus, UTT)
    harness.bus.publish_raw(UTT, b"\x00not msgpack")  # a buggy peer: must be rejected, not fatal
    harness.replay("utterances.mcap")
    got = {m.utterance_id: m for m in labels.wait_for(len(utts), 30)}
    assert set(got) == {u.utterance_id for u in utts}
    by_text = {u.text: got[u.utterance_id].label.value for u in utts}
    expect = {"alright if i pressed": "CONSENT", "raise both arms": "INSTRUCTION", "scan from last week": "NEITHER"}
    for fragment, label in expect.items():
        text = next(t for t in by_text if fragment in t.lower())
        assert by_text[text] == label, text
    assert all(m.t0 == u.t0 and m.text == u.text for u in utts for m in [got[u.utterance_id]])
    states = Collector()
    harness.bus.subscribe_raw(
        keys.state_key("pepper1", "gsd"), lambda s: states(decode(s.payload.to_bytes(), ServiceState))
    )
    state = states.wait_for(1, 10)[0]
    assert state.counters.get("rejected", 0) >= 1


def test_sgen_answers_the_neither_labels(harness):
    labels = recorded("labels_trajectories.mcap", LABEL)
    neither = {m.utterance_id for m in labels if m.label.value in ("NEITHER", "UNKNOWN")}
    assert neither, "the recording must hold NEITHER sentences"
    trajs = Collector()
    harness.bus.subscribe(keys.SGEN_TRAJECTORY, Trajectory, trajs)
    harness.start("sgen")
    wait_matched(harness.bus, UTT)
    harness.replay("utterances.mcap")
    harness.replay("labels_trajectories.mcap", [LABEL])
    got = trajs.wait_for(len(neither), 30)
    assert {t.utterance_id for t in got} == neither
    utts = {u.utterance_id: u for u in recorded("utterances.mcap", UTT)}
    for t in got:
        assert t.source == "sgen"
        assert np.all(t.angles >= LOWER - 1e-9) and np.all(t.angles <= UPPER + 1e-9)
        assert t.times[-1] == pytest.approx(utts[t.utterance_id].t1 - utts[t.utterance_id].t0, abs=0.25)


def test_motion_executes_every_recorded_utterance(harness):
    labels = recorded("labels_trajectories.mcap", LABEL)
    outcomes, sent = Collector(), Collector()
    harness.bus.subscribe(keys.MOTION_OUTCOME, Outcome, outcomes)
    harness.bus.subscribe(keys.MOTION_SENT, Trajectory, sent)
    harness.start(
        "motion",
        "--set",
        "auto_activate=true",
        "--set",
        "backend=record",
        "--set",
        f"record_path={harness.tmp / 'sent.jsonl'}",
    )
    wait_matched(harness.bus, LABEL)
    harness.replay("labels_trajectories.mcap", speed=4.0)
    got = {o.utterance_id: o for o in outcomes.wait_for(len(labels), 90)}
    assert set(got) == {m.utterance_id for m in labels}
    for lab in labels:
        o = got[lab.utterance_id]
        assert o.status == "executed", o
        want = "mimic" if lab.label.value in ("CONSENT", "INSTRUCTION") else "sgen"
        assert o.source == want
    for t in sent.wait_for(len(labels), 10):
        assert np.all(t.angles >= LOWER) and np.all(t.angles <= UPPER)


@pytest.mark.slow
def test_asr_turns_recorded_audio_into_the_three_sentences(harness):
    utts = Collector()
    harness.bus.subscribe(keys.UTTERANCE, Utterance, utts)
    harness.start("asr")
    wait_matched(harness.bus, keys.key("pepper1", keys.AUDIO))
    harness.replay("audio_3_sentences.mcap", speed=2.0)
    want = [u.text for u in recorded("utterances.mcap", UTT)[:3]]
    got = utts.wait_for(3, 60)
    assert len(got) == 3
    for heard, said in zip(got, want):
        ratio = difflib.SequenceMatcher(None, heard.text.lower(), said.lower()).ratio()
        assert ratio > 0.8, (heard.text, said)
        assert heard.t1 > heard.t0 and len(heard.audio) > 0
