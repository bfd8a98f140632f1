"""The embedded co-speech gesture generator (CPU, no model): prosody times the strokes.

1. services.sgen.prosody finds the onsets of the sentence and how stressed each is.
2. The strongest onsets, at least ``min_gap_s`` apart and away from the ends, become
   stroke apexes: the hand stops exactly there (zero velocity), so the motion's
   velocity minima fall on the speech's onsets.
3. Each stroke gets a shape from services.sgen.gestures: a word cue near it in the
   text (you/this -> deictic, maybe -> shrug, all/every -> open palms) or a beat;
   hand, size and small offsets are drawn from a seeded generator, so no two
   sentences (and no two seeds) look the same, and the same seed repeats exactly.
4. Keyframes are joined by cubic Hermite segments: a stroke is prepared through
   the shape's home pose while drifting sideways (a loop, so no stop there), the
   head nods a little on each apex, the torso leans slightly while gesturing, and
   the motion starts and ends at the calm rest pose.
5. Sampled at ``rate_hz``, clamped inside the limits and velocity-limited (VMAX).
"""

from __future__ import annotations

import logging
import re
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from common.joints import INDEX, REST_POSE
from services.sgen.gestures import SHAPES, arm_columns, cue_for, pose_with
from services.sgen.prosody import Prosody, analyse
from services.sgen.shaping import finish

log = logging.getLogger(__name__)
VERSION = 1
_WORD = re.compile(r"[A-Za-z]+(?:'[A-Za-z]+)?")


@dataclass(frozen=True)
class EmbeddedOptions:
    rate_hz: float = 25.0  #: output frame rate
    amplitude: float = 1.0  #: scale of every stroke (0: stay at rest)
    min_gap_s: float = 0.45  #: shortest time between two stroke apexes
    prep_s: float = 0.30  #: how long before its apex a stroke leaves its home pose
    lead_in_s: float = 0.45  #: no apex earlier than this (time to leave the rest pose)
    retract_s: float = 0.70  #: time from the last apex back to rest
    min_weight: float = 0.35  #: onsets weaker than this are never strokes


@dataclass
class Generated:
    times: np.ndarray
    angles: np.ndarray
    info: dict[str, Any] = field(default_factory=dict)
    prosody: Prosody | None = None


def _cue_times(text: str, p: Prosody) -> list[tuple[float, str]]:
    """(approximate time, shape) of each cue word: words spread over the voiced span."""
    words = [(m.start(), m.end(), m.group()) for m in _WORD.finditer(text or "")]
    if not words or not len(p.energy_db):
        return []
    loud = np.nonzero(p.energy_db > p.energy_db.max() - 35.0)[0]
    t_a, t_b = loud[0] * p.hop_s, loud[-1] * p.hop_s
    n = max(1, len(text))
    out = []
    for a, b, w in words:
        shape = cue_for(w)
        if shape:
            out.append((t_a + (a + b) / 2 / n * (t_b - t_a), shape))
    return out


def select_strokes(p: Prosody, duration: float, opts: EmbeddedOptions, rng: np.random.Generator) -> np.ndarray:
    """Apex times: strongest onsets first, spaced by min_gap_s (jittered), sorted."""
    lo, hi = opts.lead_in_s, duration - opts.retract_s
    ok = [(w, t) for t, w in zip(p.onsets, p.onset_weights) if lo <= t <= hi and w >= opts.min_weight]
    ok.sort(reverse=True)
    chosen: list[float] = []
    for _w, t in ok:
        gap = opts.min_gap_s * rng.uniform(0.9, 1.3)
        if all(abs(t - c) >= gap for c in chosen):
            chosen.append(float(t))
    return np.array(sorted(chosen))


def _hermite(kt: np.ndarray, kp: np.ndarray, kv: np.ndarray, t: np.ndarray) -> np.ndarray:
    i = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, len(kt) - 2)
    h = kt[i + 1] - kt[i]
    s = ((t - kt[i]) / h)[:, None]
    h = h[:, None]
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * kp[i] + h10 * h * kv[i] + h01 * kp[i + 1] + h11 * h * kv[i + 1]


def generate(
    samples: np.ndarray,
    sample_rate: int,
    text: str = "",
    seed: int = 0,
    duration: float | None = None,
    opts: EmbeddedOptions = EmbeddedOptions(),
) -> Generated:
    """A gesture trajectory for one sentence: times 0..duration (default: the audio's)."""
    t_start = time.perf_counter()
    p = analyse(samples, sample_rate)
    dur = float(duration if duration is not None else p.duration)
    dur = max(dur, 2.0 / opts.rate_hz)
    rng = np.random.default_rng(seed)
    apexes = select_strokes(p, dur, opts, rng)
    cues = _cue_times(text, p)
    weight_at = dict(zip(np.round(p.onsets, 4), p.onset_weights))
    keys_t: list[float] = [0.0]
    keys_p: list[np.ndarray] = [REST_POSE.copy()]
    keys_v: list[np.ndarray | None] = [np.zeros_like(REST_POSE)]
    used: list[str] = []
    yaw = 0.0
    prev_apex_t, prev_pose = 0.0, REST_POSE.copy()
    for t in apexes:
        near = [s for ct, s in cues if abs(ct - t) < 0.4]
        shape = SHAPES[near[0]] if near else SHAPES[rng.choice(["beat"] * 7 + ["open_palms", "deictic", "rest"])]
        used.append(shape.name)
        w = weight_at.get(round(float(t), 4), 0.6)
        amp = opts.amplitude * (0.55 + 0.6 * w) * rng.uniform(0.85, 1.15)
        if shape.hands == "both":
            sides: tuple[str, ...] = ("R", "L")
        else:
            sides = (rng.choice(["R", "L"], p=[0.65, 0.35]),) if rng.random() > 0.25 else ("R", "L")
        home_arms, apex_arms, loop = {}, {}, np.zeros(12)
        for side in sides:
            jitter = rng.normal(0.0, 0.05, 4)
            home = np.array(shape.home) + jitter
            home_arms[side] = home
            apex_arms[side] = home + amp * (np.array(shape.apex) - np.array(shape.home)) + 0.5 * jitter
            sign = np.array([1.0, -1.0, -1.0, -1.0]) if side == "L" else 1.0
            loop[arm_columns(side)] = np.array(shape.loop) * sign
        yaw = float(np.clip(0.6 * yaw + rng.normal(0.0, 0.12), -0.35, 0.35))
        lean = 0.04 * amp
        home_pose = pose_with(home_arms)
        apex_pose = pose_with(apex_arms)
        for pose in (home_pose, apex_pose):
            pose[INDEX["HeadYaw"]] = yaw
            pose[INDEX["HipPitch"]] = lean
        apex_pose[INDEX["HeadPitch"]] += shape.head_pitch * amp
        prep = min(opts.prep_s, 0.45 * (t - prev_apex_t))
        t_home = t - prep
        speed = float(np.linalg.norm(apex_pose - home_pose)) / max(prep, 1e-3)
        v_home = loop / max(float(np.linalg.norm(loop)), 1e-9) * 0.8 * speed
        for side in {"R", "L"} - set(sides):  # the idle arm drifts back to rest, no jump
            cols = arm_columns(side)
            f = (t_home - prev_apex_t) / max(t - prev_apex_t, 1e-3)
            home_pose[cols] = prev_pose[cols] + f * (REST_POSE[cols] - prev_pose[cols])
            v_home[cols] = (REST_POSE[cols] - prev_pose[cols]) / max(t - prev_apex_t, 1e-3)
        keys_t += [t_home, float(t)]
        keys_p += [home_pose, apex_pose]
        keys_v += [v_home, np.zeros(12)]
        prev_apex_t, prev_pose = float(t), apex_pose
    t_rest = min(dur, prev_apex_t + opts.retract_s) if len(apexes) else dur
    if t_rest > keys_t[-1] + 1e-6:
        keys_t.append(t_rest)
        keys_p.append(REST_POSE.copy())
        keys_v.append(np.zeros(12))
    if dur > keys_t[-1] + 1e-6:
        keys_t.append(dur)
        keys_p.append(REST_POSE.copy())
        keys_v.append(np.zeros(12))
    kt = np.array(keys_t)
    kp = np.array(keys_p)
    kv = np.array([v if v is not None else np.zeros(12) for v in keys_v])
    n = max(2, int(round(dur * opts.rate_hz)) + 1)
    times = np.linspace(0.0, dur, n)
    angles = _hermite(kt, kp, kv, times)
    angles, limited = finish(times, angles)
    info = {
        "generator": "embedded",
        "version": VERSION,
        "seed": int(seed),
        "strokes": len(apexes),
        "gestures": used,
        "apex_times": [round(float(a), 3) for a in apexes],
        "onsets": len(p.onsets),
        "velocity_limited_frames": limited,
        "compute_ms": round(1000 * (time.perf_counter() - t_start), 2),
    }
    return Generated(times, angles, info, p)
