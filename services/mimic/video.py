"""``medgest mimic video``: a whole clip -> trajectory file, report, plot, picture.

Every frame goes through pose + the chosen mapping; the trajectory keeps every Nth
frame (plus the last) at times index / fps, so it plays as long as the clip. The
report holds frames, frames_with_person, fps (frames processed per second of pose
+ mapping time) and fidelity_deg: the limb-direction error of the output angles
against the person's own world-landmark directions (mean, p90, per limb), next to
the best Pepper's joint ranges allow on the same frames.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from services.mimic.fidelity import best_errors, limb_errors, summarize
from services.mimic.frames import Source
from services.mimic.keyframes import clip_keyframes
from services.mimic.landmarks import PoseObs
from services.mimic.pipeline import Mimic, Step

log = logging.getLogger(__name__)


@dataclass
class ClipResult:
    fps_clip: float
    steps: list[Step]
    obs: list[PoseObs | None]
    process_s: float
    frames_rgb: dict[int, np.ndarray] = field(default_factory=dict)

    @property
    def angles(self) -> np.ndarray:
        return np.stack([s.angles for s in self.steps])


def run_clip(
    src: Source, mimic: Mimic, estimator: Any, max_frames: int | None = None, keep_frames: tuple[int, ...] = ()
) -> ClipResult:
    steps, obs_list, spent, kept = [], [], 0.0, {}
    for i, rgb in enumerate(src.frames()):
        if max_frames is not None and i >= max_frames:
            break
        t0 = time.perf_counter()
        obs = estimator.process(rgb)
        step = mimic.step(i / src.fps, obs)
        spent += time.perf_counter() - t0
        steps.append(step)
        obs_list.append(obs)
        if i in keep_frames:
            kept[i] = rgb
    return ClipResult(src.fps, steps, obs_list, spent, kept)


def fidelity(steps: list[Step], with_best: bool = True) -> dict[str, Any]:
    per, best = [], []
    for s in steps:
        if not s.limbs:
            continue
        per.append(limb_errors(s.angles, s.limbs))
        if with_best:
            best.append(best_errors(s.limbs))
    out = summarize(per)
    if with_best:
        out["best_reachable"] = summarize(best)
    return out


def played(res: ClipResult, every: int) -> list[np.ndarray]:
    """The angles the robot passes through at each frame time when the keyframes are
    played with linear interpolation (what keeping every Nth frame costs)."""
    times, keyed = trajectory(res, every)
    t_all = np.arange(len(res.steps)) / res.fps_clip
    return list(np.stack([np.interp(t_all, times, keyed[:, j]) for j in range(keyed.shape[1])], axis=1))


def report(res: ClipResult, method: str, every: int, with_best: bool = True) -> dict[str, Any]:
    n = len(res.steps)
    play = played(res, every) if n else []
    raw = [limb_errors(s.raw, s.limbs) for s in res.steps if s.limbs and s.raw is not None]
    return {
        "method": method,
        "frames": n,
        "frames_with_person": int(sum(s.person for s in res.steps)),
        "fps": round(n / res.process_s, 1) if res.process_s > 0 else None,
        "clip_fps": res.fps_clip,
        "duration_s": round((n - 1) / res.fps_clip, 3) if n else 0.0,
        "keyframe_every": every,
        "fidelity_deg": fidelity(res.steps, with_best),
        # the same limbs: the frame's own mapping before smoothing / speed limit, and
        # the keyframed trajectory as played (linear between keyframes)
        "fidelity_raw_deg": summarize(raw),
        "fidelity_keyframes_deg": summarize([limb_errors(a, s.limbs) for a, s in zip(play, res.steps) if s.limbs]),
    }


def trajectory(res: ClipResult, every: int) -> tuple[np.ndarray, np.ndarray]:
    return clip_keyframes(res.angles, res.fps_clip, every)


def plot_angles(path: str, res: ClipResult, times: np.ndarray, keyed: np.ndarray, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from common.joints import JOINT_NAMES

    t_all = np.arange(len(res.steps)) / res.fps_clip
    fig, axes = plt.subplots(4, 3, figsize=(13, 9), sharex=True)
    for j, ax in enumerate(axes.ravel()):
        ax.plot(t_all, res.angles[:, j], lw=1, color="0.6", label="every frame")
        ax.plot(times, keyed[:, j], "o-", ms=3, lw=1.2, color="C0", label="keyframes")
        ax.set_title(JOINT_NAMES[j], fontsize=9)
        ax.tick_params(labelsize=7)
    axes[0, 0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("s")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
