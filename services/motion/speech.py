"""The robot says each sentence as it gestures, the two starting together.

- ``Speaker`` (a Protocol): ``prepare(uid, text, audio, rate) -> duration_s`` makes the
  speech ready before its gesture starts; ``start(uid) -> unix time`` says it now.
- ``SimSpeaker`` (the simulator): the speech is espeak-ng's rendering of the text, or the
  sentence's own audio (``source="utterance"``); its start is the moment it is asked for
  (a film places the audio there, services/motion/render.py).
- ``NaoqiSpeaker`` (Pepper): ``ALTextToSpeech.say``, or ``ALAnimatedSpeech.say`` with
  ``{"bodyLanguageMode": "disabled"}`` so NAOqi adds no gestures of its own, called
  asynchronously (qi ``_async=True``) when the gesture starts. NAOqi tells no duration
  before speaking, so the duration is the heard sentence's (its audio's length).
- ``fit_to_speech``: a trajectory time-scaled to last as long as its speech; the safety
  stage then plans it within the arbiter's velocity and acceleration limits, which may
  make it longer than asked (never faster), and the fit says so.
- ``SpeechSync``: the controller's hook: prepares on the utterance, fits each trajectory
  before the engine sees it, starts the speech on the tick the gesture's first frame is
  reached and records both starts (unix s) and their offset for the Outcome.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from common.messages import Trajectory
from services.motion.safety import SafetyConfig, SafetyError, make_safe

log = logging.getLogger(__name__)
PREPARE_WAIT_S = 1.0  #: a trajectory waits at most this long for its speech's duration


class SpeechError(RuntimeError):
    """Speech cannot be made or started (one line)."""


class Speaker(Protocol):
    name: str

    def prepare(self, uid: str, text: str, audio: np.ndarray | None, rate: int) -> float: ...

    def start(self, uid: str) -> float: ...

    def stop(self) -> None:
        """Silence at once (an e-stop); never blocks the control loop for long."""
        ...


@dataclass(frozen=True)
class Fit:
    speech_s: float
    scale: float  #: factor applied to the trajectory's times
    planned_s: float  #: its duration as the safety stage plans it (>= speech_s when the limits bind)

    @property
    def limited(self) -> bool:
        return self.planned_s > self.speech_s + 0.02

    def info(self) -> dict[str, float | bool]:
        return {
            "speech_s": round(self.speech_s, 4),
            "scale": round(self.scale, 4),
            "planned_s": round(self.planned_s, 4),
            "limited": self.limited,
        }


def fit_to_speech(
    times: np.ndarray, angles: np.ndarray, speech_s: float, safety: SafetyConfig | None = None
) -> tuple[np.ndarray, Fit]:
    """``times`` scaled so the trajectory lasts ``speech_s`` (first to last frame); the
    fit reports how long the safety stage will make it (longer where the limits bind)."""
    t = np.asarray(times, float) - float(times[0])
    span = float(t[-1]) if len(t) > 1 else 0.0
    if span <= 0 or speech_s <= 0:
        return t, Fit(float(speech_s), 1.0, span)
    k = float(speech_s) / span
    scaled = t * k
    try:
        plan = make_safe(scaled, angles, safety or SafetyConfig())
        planned = float(plan.main_end - plan.main_start)
    except SafetyError:
        planned = float(scaled[-1])
    return scaled, Fit(float(speech_s), k, planned)


# -- speakers -----------------------------------------------------------------------
class SimSpeaker:
    """The simulator's voice: espeak-ng (``source="espeak"``) or the sentence's own audio."""

    name = "sim"

    def __init__(self, source: str = "utterance", synth: Callable[[str], tuple[np.ndarray, int]] | None = None):
        if source not in ("espeak", "utterance"):
            raise ValueError(f"unknown simulated speech source {source!r}; accepted: espeak, utterance")
        self.source = source
        self._synth = synth or espeak
        self.audio: OrderedDict[str, tuple[np.ndarray, int]] = OrderedDict()
        self.stops = 0

    def prepare(self, uid: str, text: str, audio: np.ndarray | None, rate: int) -> float:
        if self.source == "utterance" and audio is not None and len(audio):
            pcm, sr = np.asarray(audio, np.int16), rate
        else:
            pcm, sr = self._synth(text)
        self.audio[uid] = (pcm, sr)
        while len(self.audio) > 64:
            self.audio.popitem(last=False)
        return len(pcm) / float(sr)

    def start(self, uid: str) -> float:
        if uid not in self.audio:
            raise SpeechError(f"no speech prepared for {uid}")
        return time.time()

    def stop(self) -> None:
        self.stops += 1  # nothing plays live in the simulator: the film takes its sound from the recording


def espeak(text: str, voice: str = "en-us", wpm: int = 155) -> tuple[np.ndarray, int]:
    """espeak-ng's rendering of ``text``: (int16 samples, rate)."""
    import shutil
    import subprocess
    import tempfile
    from pathlib import Path

    import soundfile as sf

    exe = shutil.which("espeak-ng")
    if exe is None:
        raise SpeechError("espeak-ng is not installed (apt-get install espeak-ng)")
    with tempfile.TemporaryDirectory() as d:
        wav = Path(d) / "s.wav"
        res = subprocess.run([exe, "-v", voice, "-s", str(wpm), "-w", str(wav), text], capture_output=True)
        if res.returncode != 0:
            raise SpeechError(f"espeak-ng failed: {res.stderr.decode(errors='replace').strip()[:200]}")
        pcm, rate = sf.read(wav, dtype="int16")
    return (pcm if pcm.ndim == 1 else pcm[:, 0]), int(rate)


class ALTextToSpeechLike(Protocol):
    def say(self, text: str, *args: Any, **kw: Any) -> Any: ...

    def stopAll(self) -> Any: ...  # NAOqi's name


class NaoqiSpeaker:
    """Pepper's voice through a qi proxy: ALTextToSpeech, or ALAnimatedSpeech with its
    own body language off. ``say`` is called with ``_async=True`` under a deadline: the
    control loop never waits for the robot to talk. ``connect`` makes the proxy on first use."""

    name = "naoqi"
    ANIMATED_CONFIG = {"bodyLanguageMode": "disabled"}

    def __init__(
        self,
        tts: ALTextToSpeechLike | None = None,
        animated: bool = False,
        connect: Callable[[], ALTextToSpeechLike] | None = None,
        call_timeout_s: float = 0.2,
        stopper: Callable[[], ALTextToSpeechLike] | None = None,
    ):
        self.tts, self.animated, self._connect, self.call_timeout_s = tts, animated, connect, call_timeout_s
        #: the ALTextToSpeech proxy whose stopAll silences plain and animated speech alike
        #: (default: ``tts`` itself, which for animated speech is ALAnimatedSpeech)
        self._stopper = stopper
        self._text: OrderedDict[str, str] = OrderedDict()
        self.futures: list[Any] = []

    def prepare(self, uid: str, text: str, audio: np.ndarray | None, rate: int) -> float:
        from services.motion.backends.base import call_with_deadline

        if self.tts is None and self._connect is not None:
            self.tts = call_with_deadline(self._connect, timeout=3.0, what="NAOqi speech connect")
        self._text[uid] = text
        while len(self._text) > 64:
            self._text.popitem(last=False)
        if audio is not None and len(audio) and rate > 0:
            return len(audio) / float(rate)
        return max(0.5, 0.38 * len(text.split()))  # ~155 words a minute, as the robot's default

    def start(self, uid: str) -> float:
        from services.motion.backends.base import BackendError, call_with_deadline

        text = self._text.get(uid)
        if text is None or self.tts is None:
            raise SpeechError(f"no speech prepared for {uid}")
        tts = self.tts
        t = time.time()
        try:
            if self.animated:
                fut = call_with_deadline(
                    lambda: tts.say(text, self.ANIMATED_CONFIG, _async=True), timeout=self.call_timeout_s, what="say"
                )
            else:
                fut = call_with_deadline(lambda: tts.say(text, _async=True), timeout=self.call_timeout_s, what="say")
        except BackendError as exc:
            raise SpeechError(f"NAOqi say failed: {exc}") from exc
        self.futures = [f for f in self.futures[-8:] if not _done(f)] + [fut]
        return t

    def stop(self) -> None:
        from services.motion.backends.base import BackendError, call_with_deadline

        if self.tts is None:
            return  # never connected: nothing was said
        stopper, tts = self._stopper, self.tts
        try:  # the proxy lookup is a NAOqi call too: both under the deadline
            silence = lambda: (stopper() if stopper is not None else tts).stopAll()  # noqa: E731
            call_with_deadline(silence, timeout=self.call_timeout_s, what="stopAll")
        except (BackendError, RuntimeError) as exc:
            raise SpeechError(f"NAOqi stopAll failed: {exc}") from exc


def _done(fut: Any) -> bool:
    try:
        return bool(fut.isFinished())
    except Exception:
        return True


def speaker_from_settings(settings: Any) -> Speaker | None:
    """The speaker ``settings.speech`` names (None for "off"); NAOqi connects on first use."""
    kind = settings.speech
    if kind == "off":
        return None
    if kind in ("espeak", "utterance"):
        return SimSpeaker(kind)
    animated = kind == "naoqi-animated"

    def connect() -> ALTextToSpeechLike:
        from services.motion.backends.naoqi import qi_connect

        session = qi_connect(settings.naoqi_url)
        proxy = session.service("ALAnimatedSpeech" if animated else "ALTextToSpeech")
        spk.session = session  # type: ignore[attr-defined]  # kept alive with the speaker
        return proxy

    def stopper() -> ALTextToSpeechLike:
        return spk.session.service("ALTextToSpeech")  # type: ignore[attr-defined]

    spk = NaoqiSpeaker(None, animated, connect, settings.naoqi_call_timeout_s, stopper)
    return spk


# -- the controller's hook ----------------------------------------------------------
class SpeechSync:
    """Speech prepared per utterance, trajectories fitted to it, and started with the gesture."""

    def __init__(self, speaker: Speaker, safety: SafetyConfig | None = None, wait_s: float = PREPARE_WAIT_S):
        self.speaker, self.safety, self.wait_s = speaker, safety or SafetyConfig(), wait_s
        self._dur: OrderedDict[str, float] = OrderedDict()
        self._ready: dict[str, threading.Event] = {}
        self._lock = threading.Lock()
        self.failures = 0

    def on_utterance(self, uid: str, text: str, audio: np.ndarray | None, rate: int) -> None:
        """Make the speech ready, in a worker (synthesis takes a moment)."""
        with self._lock:
            if uid in self._ready:
                return
            ev = self._ready[uid] = threading.Event()
        threading.Thread(target=self._prepare, args=(uid, text, audio, rate, ev), daemon=True).start()

    def _prepare(self, uid: str, text: str, audio: np.ndarray | None, rate: int, ev: threading.Event) -> None:
        try:
            d = float(self.speaker.prepare(uid, text, audio, rate))
            with self._lock:
                self._dur[uid] = d
                while len(self._dur) > 256:
                    old, _ = self._dur.popitem(last=False)
                    self._ready.pop(old, None)
        except Exception as exc:
            self.failures += 1
            log.warning("speech for %s not prepared: %s", uid, exc)
        finally:
            ev.set()

    def duration(self, uid: str) -> float | None:
        ev = self._ready.get(uid)
        if ev is None or not ev.wait(self.wait_s):
            return None
        return self._dur.get(uid)

    def fit(self, traj: Trajectory) -> Trajectory:
        """The trajectory time-scaled to its sentence's speech (unchanged when there is none)."""
        d = self.duration(traj.utterance_id)
        if d is None or len(traj.times) < 2:
            return traj
        times, fit = fit_to_speech(traj.times, traj.angles, d, self.safety)
        log.info(
            "fitted %s/%s to %.2f s of speech (x%.2f, planned %.2f s)",
            traj.utterance_id,
            traj.source,
            d,
            fit.scale,
            fit.planned_s,
        )
        return traj.model_copy(update={"times": times, "info": {**traj.info, "speech_fit": fit.info()}})

    def on_tick(self, playing: Any, now: float, dt: float) -> None:
        """Called after each control tick with the engine's current ``Playing``: on the
        tick its first trajectory frame is reached, say its sentence and keep the marks
        on it (``playing.speech``) for its Outcome."""
        if playing is None or playing.job is None or playing.speech is not None:
            return
        main = float(getattr(playing.plan, "main_start", 0.0))
        if now - playing.t0 < main - dt / 2:
            return
        marks = self.start(playing.job.label.utterance_id, playing.t_start_wall + main)
        playing.speech = marks or {}

    def stop(self) -> None:
        """An e-stop: the robot stops talking with its arm. A failure is logged and counted."""
        try:
            self.speaker.stop()
        except SpeechError as exc:
            self.failures += 1
            log.warning("speech not stopped: %s", exc)

    def start(self, uid: str, gesture_start: float) -> dict[str, float] | None:
        """Say ``uid`` now; the marks for its Outcome (None when it has no speech)."""
        if self._dur.get(uid) is None:
            return None
        try:
            t = self.speaker.start(uid)
        except SpeechError as exc:
            self.failures += 1
            log.warning("speech for %s not started: %s", uid, exc)
            return None
        return {"speech_start": t, "gesture_start": gesture_start, "speech_offset_ms": (t - gesture_start) * 1000.0}
