"""Speech with the gesture: the fit to the speech's duration stays within the limits,
both start together, and the Outcome says when each started."""

import time

import numpy as np
import pytest

from common.joints import VMAX
from services.motion.config import Settings
from services.motion.safety import SafetyConfig, make_safe
from services.motion.speech import (
    NaoqiSpeaker,
    SimSpeaker,
    SpeechError,
    SpeechSync,
    fit_to_speech,
    speaker_from_settings,
)
from tests.motion.helpers import gesture, label, playing, traj, utterance
from tests.motion.test_engine import DT, done, engine, outcomes


def test_fit_stretches_and_compresses_to_the_speech():
    t, a = gesture(2.0, 51, amp=0.3)
    for speech_s in (1.0, 3.5):
        times, fit = fit_to_speech(t, a, speech_s)
        assert times[0] == 0 and times[-1] == pytest.approx(speech_s)
        assert fit.scale == pytest.approx(speech_s / 2.0) and not fit.limited
        assert fit.planned_s == pytest.approx(speech_s, abs=0.02)


def test_fit_never_goes_beyond_the_limits():
    t, a = gesture(2.0, 51, amp=1.2)  # a wide gesture squeezed into 0.3 s of speech
    times, fit = fit_to_speech(t, a, 0.3)
    assert fit.limited and fit.planned_s > 0.3
    cfg = SafetyConfig()
    plan = make_safe(times, a, cfg)
    v = np.abs(np.diff(plan.angles, axis=0)) / np.diff(plan.times)[:, None]
    assert np.all(v <= VMAX * cfg.vel_scale + 1e-6)
    assert plan.main_end - plan.main_start == pytest.approx(fit.planned_s, abs=1e-6)


class FakeSpeaker:
    name = "fake"

    def __init__(self, wall):
        self.wall, self.said, self.prepared = wall, [], {}

    def prepare(self, uid, text, audio, rate):
        self.prepared[uid] = text
        return 1.6

    def start(self, uid):
        self.said.append(uid)
        return self.wall()


def test_speech_starts_with_the_gesture_and_the_outcome_says_so():
    e, clock = engine()
    wall = e._wall
    spk = FakeSpeaker(lambda: clock.t + wall)
    sync = SpeechSync(spk, e.cfg.safety, wait_s=2.0)
    sync.on_utterance("u1", "breathe in", None, 16000)
    fitted = sync.fit(traj("u1", duration=1.0))
    assert fitted.times[-1] == pytest.approx(1.6) and fitted.info["speech_fit"]["speech_s"] == 1.6
    e.on_utterance("u1", clock.t)
    e.on_label(label("u1", "CONSENT"), clock.t)
    e.on_trajectory(fitted, clock.t)
    outs = []
    while not done(1)(outs) and clock.t < 1030:
        clock.t += DT
        outs.append(e.tick(clock.t))
        sync.on_tick(e.current, clock.t, DT)
    (o,) = outcomes(outs)
    assert o.status == "executed" and spk.said == ["u1"]
    assert abs(o.speech_offset_ms) <= DT / 2 * 1000 + 1e-6
    assert o.speech_start == pytest.approx(o.gesture_start, abs=DT)
    assert o.gesture_start > wall + 1000  # the first trajectory frame, after the blend in


def test_no_speech_no_marks_and_unprepared_trajectories_pass_unchanged():
    e, clock = engine()
    sync = SpeechSync(FakeSpeaker(lambda: 0.0), e.cfg.safety)
    tr = traj("u9")
    assert sync.fit(tr) is tr  # no utterance seen: nothing to fit to
    e.on_label(label("u9", "CONSENT"), clock.t)
    e.on_trajectory(tr, clock.t)
    outs = []
    while not done(1)(outs) and clock.t < 1030:
        clock.t += DT
        outs.append(e.tick(clock.t))
        sync.on_tick(e.current, clock.t, DT)
    (o,) = outcomes(outs)
    assert o.status == "executed" and o.speech_start is None and o.speech_offset_ms is None


def test_sim_speaker_uses_the_sentences_audio_or_espeak():
    spk = SimSpeaker("utterance", synth=lambda text: (np.zeros(8000, np.int16), 16000))
    assert spk.prepare("a", "hello", np.zeros(24000, np.int16), 16000) == pytest.approx(1.5)
    assert spk.prepare("b", "hello", None, 16000) == pytest.approx(0.5)
    assert spk.start("a") > 0
    with pytest.raises(SpeechError):
        spk.start("zzz")
    with pytest.raises(ValueError):
        SimSpeaker("radio")


@pytest.mark.slow
def test_espeak_says_a_sentence():
    spk = SimSpeaker("espeak")
    d = spk.prepare("a", "Take a deep breath in for me", None, 16000)
    assert 1.0 < d < 4.0


class FakeTTS:
    def __init__(self, fail=False):
        self.calls, self.fail = [], fail

    def say(self, text, *args, **kw):
        if self.fail:
            raise RuntimeError("ALTextToSpeech is gone")
        self.calls.append((text, args, kw))
        return "future"


def test_naoqi_speaker_calls_say_asynchronously_without_its_own_gestures():
    tts = FakeTTS()
    spk = NaoqiSpeaker(tts, animated=True)
    assert spk.prepare("u", "Lift your arm", np.zeros(16000, np.int16), 16000) == pytest.approx(1.0)
    spk.start("u")
    assert tts.calls == [("Lift your arm", ({"bodyLanguageMode": "disabled"},), {"_async": True})]
    plain = NaoqiSpeaker(FakeTTS())
    plain.prepare("u", "Lift your arm", None, 16000)
    plain.start("u")
    assert plain.tts.calls == [("Lift your arm", (), {"_async": True})]
    broken = NaoqiSpeaker(FakeTTS(fail=True))
    broken.prepare("u", "x", None, 16000)
    with pytest.raises(SpeechError) as e:
        broken.start("u")
    assert "ALTextToSpeech is gone" in str(e.value) and "\n" not in str(e.value)


def test_speaker_from_settings():
    assert speaker_from_settings(Settings()) is None
    assert isinstance(speaker_from_settings(Settings(speech="utterance")), SimSpeaker)
    spk = speaker_from_settings(Settings(speech="naoqi-animated"))
    assert isinstance(spk, NaoqiSpeaker) and spk.animated and spk.tts is None  # connects on first use
    with pytest.raises(ValueError):
        Settings(speech="loud")


class StoppableTTS(FakeTTS):
    def __init__(self, fail=False):
        super().__init__(fail)
        self.stopped = 0

    def stopAll(self):  # NAOqi's name
        if self.fail:
            raise RuntimeError("ALTextToSpeech is gone")
        self.stopped += 1


def test_naoqi_speaker_stops_all_speech_through_altexttospeech():
    animated, plain = StoppableTTS(), StoppableTTS()
    spk = NaoqiSpeaker(animated, animated=True, stopper=lambda: plain)
    spk.stop()
    assert plain.stopped == 1 and animated.stopped == 0  # ALAnimatedSpeech is silenced by ALTextToSpeech.stopAll
    alone = NaoqiSpeaker(plain)
    alone.stop()
    assert plain.stopped == 2
    NaoqiSpeaker(None, connect=lambda: pytest.fail("connected only to stop")).stop()  # never spoke: nothing to do
    with pytest.raises(SpeechError, match="stopAll failed"):
        NaoqiSpeaker(StoppableTTS(fail=True)).stop()


def test_an_estop_silences_the_robot_with_its_arm():
    from common.messages import MotionCommand
    from services.motion.speech import SpeechSync
    from tests.motion.test_backends import FlakyBackend, _wait

    class Quietable(FakeSpeaker):
        def __init__(self):
            super().__init__(time.time)
            self.stops = 0

        def stop(self):
            self.stops += 1

    spk = Quietable()
    b = FlakyBackend()
    with playing(b, None, speech=SpeechSync(spk)) as (e, ctl, outs, stop):
        ctl.on_utterance(utterance("q1"))
        ctl.on_label(label("q1"))
        ctl.on_trajectory(traj("q1", duration=3.0))
        assert _wait(lambda: spk.said == ["q1"], 5.0)
        assert spk.stops == 0
        ctl.on_command(MotionCommand(robot="pepper1", command="estop", reason="test"))
        assert _wait(lambda: spk.stops == 1, 2.0)
        assert _wait(lambda: e.estop, 1.0) and spk.stops == 1  # once per e-stop, not per tick
