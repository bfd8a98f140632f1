"""Pairing utterances with labels (label first, last, ignored, expired, duplicated)."""

from __future__ import annotations

import numpy as np

from common.joints import within_limits
from common.messages import Label, SpeechAct, Utterance
from services.sgen.config import Settings
from services.sgen.core import SgenCore
from services.sgen.generators import EmbeddedGenerator, seed_for


def utt(uid, audio=None, t0=100.0, t1=102.0):
    audio = np.zeros(int((t1 - t0) * 16000), np.int16) if audio is None else audio
    return Utterance(
        robot="pepper1", utterance_id=uid, seq=0, text="hello there", t0=t0, t1=t1, confidence=0.9, audio=audio
    )


def lab(uid, label=SpeechAct.NEITHER):
    return Label(
        robot="pepper1",
        utterance_id=uid,
        label=label,
        confidence=0.8,
        backend="test",
        latency_ms=1.0,
        t0=100.0,
        t1=102.0,
    )


class Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def test_pairing_in_either_order_once():
    core = SgenCore(Settings())
    assert core.on_utterance(utt("a")) is None
    job = core.on_label(lab("a"))
    assert job is not None and job.utterance.utterance_id == "a"
    assert core.on_label(lab("a")) is None and core.counters["duplicates"] == 1
    assert core.on_label(lab("b", SpeechAct.UNKNOWN)) is None
    job = core.on_utterance(utt("b"))
    assert job is not None and job.label.label == SpeechAct.UNKNOWN


def test_consent_and_instruction_ignored():
    core = SgenCore(Settings())
    core.on_utterance(utt("c"))
    assert core.on_label(lab("c", SpeechAct.CONSENT)) is None
    assert core.on_label(lab("c", SpeechAct.INSTRUCTION)) is None
    assert core.counters["labels_ignored"] == 2


def test_pending_label_expires_and_cache_is_bounded():
    clock = Clock()
    core = SgenCore(Settings(pending_label_s=5.0, max_cached_utterances=3), clock=clock)
    core.on_label(lab("late"))
    clock.t = 6.0
    assert core.on_utterance(utt("late")) is None
    assert core.counters["labels_expired"] == 1
    for i in range(5):
        core.on_utterance(utt(f"u{i}"))
    assert core.stats()["cached"] == 3
    assert core.on_label(lab("u0")) is None  # evicted: waits as pending
    assert core.on_label(lab("u4")) is not None


def test_trajectory_covers_the_sentence():
    core = SgenCore(Settings())
    rng = np.random.default_rng(0)
    audio = (rng.normal(0, 3000, 32000)).astype(np.int16)
    core.on_utterance(utt("d", audio=audio, t0=50.0, t1=52.5))
    traj = core.trajectory(core.on_label(lab("d")), EmbeddedGenerator(Settings()))
    assert traj.source == "sgen" and traj.utterance_id == "d"
    assert traj.times[0] == 0 and abs(traj.times[-1] - 2.5) < 1e-9
    assert within_limits(traj.angles)
    assert traj.info["generator"] == "embedded" and traj.info["seed"] == seed_for("d", None)
    assert traj.info["label"] == "NEITHER"
    assert seed_for("d", 7) == 7


def test_unusable_audio_rests_through_the_sentence():
    from common.joints import REST_POSE
    from services.sgen.generators import GestureRequest

    req = GestureRequest("e", "hi", np.zeros(50, np.int16), 1000, 1.5, seed=0)
    g = EmbeddedGenerator(Settings()).generate(req)
    assert "audio_error" in g.info and np.allclose(g.angles, REST_POSE) and abs(g.times[-1] - 1.5) < 1e-9


def test_one_busy_robot_cannot_evict_another_robots_sentences():
    core = SgenCore(Settings(max_cached_utterances=2))
    core.on_utterance(utt("quiet-0").model_copy(update={"robot": "pepper2"}))
    for i in range(10):  # pepper1 talks on while its labels lag
        core.on_utterance(utt(f"busy-{i}"))
    assert core.counters["utterances_evicted"] == 8 and core.stats()["cached"] == 3
    quiet = lab("quiet-0").model_copy(update={"robot": "pepper2"})
    assert core.on_label(quiet) is not None  # still there, its gesture is made
    assert core.on_label(lab("busy-0")) is None  # evicted: counted, and waits as pending
