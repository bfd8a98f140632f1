"""One sentence's clips: its speech, its two gestures fitted to that speech and planned by
the arbiter's safety stage (so the robot in the clip moves as the real one would), filmed.

The gesture makers and the voice are small interfaces, so tests pass fakes:
``Voice(text) -> (int16 samples, rate)``; ``Gestures.mimic(sentence, speech_s)`` and
``Gestures.sgen(sentence, samples, rate)`` -> (times, angles). ``StudyGestures`` is the
real pair: the mimic pipeline over the sentence's window of the clinician's video, and
sgen's embedded generator on the speech.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from apps.study.sentences import Sentence
from common.joints import REST_POSE
from services.motion.render import Encoder, Renderer, blend, mux, sample, text_box
from services.motion.safety import SafeTrajectory, SafetyConfig, make_safe
from services.motion.speech import fit_to_speech

log = logging.getLogger(__name__)
Voice = Callable[[str], tuple[np.ndarray, int]]
TAIL_S = 0.4  #: still frames after the gesture and the speech end


class Gestures(Protocol):
    def mimic(self, sentence: Sentence, speech_s: float) -> tuple[np.ndarray, np.ndarray]: ...

    def sgen(self, sentence: Sentence, samples: np.ndarray, rate: int) -> tuple[np.ndarray, np.ndarray]: ...


@dataclass
class Take:
    """A sentence ready to film: its speech and each condition's safe plan."""

    sentence: Sentence
    speech: np.ndarray
    rate: int
    plans: dict[str, SafeTrajectory]
    fits: dict[str, dict]

    @property
    def speech_s(self) -> float:
        return len(self.speech) / float(self.rate)


def take(sentence: Sentence, voice: Voice, gestures: Gestures, safety: SafetyConfig) -> Take:
    """Speech, gestures, fitted and planned (raises with a one-line reason)."""
    pcm, rate = voice(sentence.text)
    if len(pcm) == 0:
        raise ValueError("the voice made no sound")
    speech_s = len(pcm) / float(rate)
    made = {"mimic": gestures.mimic(sentence, speech_s), "sgen": gestures.sgen(sentence, pcm, rate)}
    plans, fits = {}, {}
    for cond, (times, angles) in made.items():
        fitted, fit = fit_to_speech(times, angles, speech_s, safety)
        plans[cond] = make_safe(fitted, angles, safety, start_pose=REST_POSE, end_pose=REST_POSE)
        fits[cond] = fit.info()
    return Take(sentence, np.asarray(pcm, np.int16), int(rate), plans, fits)


def _track(speech: np.ndarray, rate: int, at_s: float, duration_s: float) -> np.ndarray:
    """Silence of ``duration_s`` with ``speech`` starting at ``at_s``."""
    out = np.zeros(int(round(duration_s * rate)), np.int16)
    i = int(round(at_s * rate))
    n = max(0, min(len(speech), len(out) - i))
    out[i : i + n] = speech[:n]
    return out


def film(
    plan: SafeTrajectory,
    speech_s: float,
    renderer: Renderer,
    out: Path,
    fps: int,
    overlay: np.ndarray | None = None,
) -> float:
    """The silent clip of ``plan`` (its speech would start as its first frame is reached);
    ``overlay`` (RGBA) is shown over the middle of the clip. Returns the clip's duration."""
    duration = max(plan.duration, plan.main_start + speech_s) + TAIL_S
    poses = sample(plan.times, plan.angles, fps, duration)
    view = renderer.view
    n = len(poses)
    with Encoder(out, view.width, view.height, fps) as enc:
        for i, frame in enumerate(renderer.frames(poses)):
            if overlay is not None and n // 6 <= i < n - n // 6:
                blend(frame, overlay, (view.width - overlay.shape[1]) // 2, (view.height - overlay.shape[0]) // 2)
            enc.write(frame)
    return n / fps


def with_speech(silent: Path, plan: SafeTrajectory, speech: np.ndarray, rate: int, duration: float, out: Path) -> None:
    mux(silent, _track(speech, rate, plan.main_start, duration), rate, out)


def check_card(value: int, width: int, height: int) -> np.ndarray:
    """The attention check's request, sized to the picture."""
    px = max(8, height // 16)
    lines = [("Attention!", int(px * 1.2), True), (f"Please rate this clip {value}.", px, False)]
    return text_box(lines, width=max(16, min(width - 2 * px, 14 * px)))


def check_words(value: int) -> str:
    return f"Attention! Please rate this clip {value}."


class StudyGestures:
    """The real gesture makers: mimic on the clinician's video, sgen on the speech."""

    def __init__(self, keyframe_every: int = 12, seed: int = 0):
        self.every, self.seed = keyframe_every, seed
        self._clips: dict[Path, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def _mapped(self, video: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(frame times, angles, person seen) of a whole video, once per video."""
        if video not in self._clips:
            from services.mimic.config import Settings
            from services.mimic.frames import open_source
            from services.mimic.pipeline import Mimic
            from services.mimic.pose import PoseEstimator
            from services.mimic.video import run_clip

            settings = Settings(keyframe_every=self.every)
            mimic = Mimic(settings.method, settings.neutral_pose(), settings.map_options(), settings.track_options())
            src = open_source(str(video))
            with src, PoseEstimator(max_width=settings.max_width) as est:
                res = run_clip(src, mimic, est)
            if not res.steps:
                raise ValueError(f"{video.name}: no frames decoded")
            t = np.array([s.t for s in res.steps])
            self._clips[video] = (t, res.angles, np.array([s.person for s in res.steps]))
        return self._clips[video]

    def mimic(self, sentence: Sentence, speech_s: float) -> tuple[np.ndarray, np.ndarray]:
        from services.mimic.config import Settings
        from services.mimic.keyframes import window_trajectory

        t, angles, person = self._mapped(sentence.video)
        t0 = sentence.video_start
        if t0 > t[-1]:
            raise ValueError(f"video_start {t0:g} s is past the end of {sentence.video.name} ({t[-1]:.1f} s)")
        t1 = min(t0 + speech_s, float(t[-1]))
        inside = (t >= t0) & (t <= t1)
        times, ang, _ = window_trajectory(
            t[inside], angles[inside], person[inside], t0, t1, self.every, Settings().neutral_pose()
        )
        return times, ang

    def sgen(self, sentence: Sentence, samples: np.ndarray, rate: int) -> tuple[np.ndarray, np.ndarray]:
        from services.sgen.embedded import generate

        g = generate(samples, rate, sentence.text, seed=self.seed)
        return g.times, g.angles
