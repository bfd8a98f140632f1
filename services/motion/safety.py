"""The safety stage: whatever comes in, what goes out stays inside Pepper's limits.

Pure functions (no bus, no backend), used by the arbiter before anything is sent and
by ``medgest motion check`` offline. Steps, in order:

1. shape: angles must be (n, 12) with n >= 1 and one time per row, else
   ``SafetyError`` (rejected, never passed on);
2. NaN / inf: angles are repaired by holding the last finite value of each joint
   (the first finite one, or the start pose, before it); non-finite or decreasing
   times become zero-length segments that step 5 stretches;
3. positions are clamped to common.joints limits shrunk by ``margin``;
4. a blend from ``start_pose`` into the first frame and from the last frame to
   ``end_pose`` (minimum-jerk, sampled every ``blend_dt``) when those are given;
5. velocity: each segment lasts at least ``max|dq| / vmax`` (time-scaling: frames are
   never cut, a too-fast trajectory reaches every target later);
6. acceleration: segments around waypoints that accelerate too hard are stretched,
   with a uniform slow-down as the guaranteed last resort (a uniform scale k divides
   every discrete acceleration by k**2);
7. corners whose velocity change needs more than one control period at amax get a
   parabolic blend (sampled every ``blend_dt``), so the 50 Hz stream accelerates at
   most amax; such a corner is cut by at most |dv| * tb / 8 instead of overshot;
8. a final check; a violation there is a bug and raises ``SafetyError``.

``with_blend_in`` adds step 4's blend from the start pose to a plan made without one:
the arbiter plans a gesture off its control loop and blends in from where the arm is
when it starts. The player (services.motion.engine) adds one more guard on what it
streams: an acceleration- and limit-aware tracker that follows a smooth plan exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from common.joints import LOWER, N_JOINTS, UPPER, VMAX

_MJ_PEAK_V = 1.875  # peak velocity of a minimum-jerk move, in units of D/T
_MJ_PEAK_A = 5.7735  # peak acceleration, in units of D/T^2
_MIN_SEG = 1e-6  # shortest segment kept (s); keeps times strictly increasing in floating point


class SafetyError(ValueError):
    """Input the safety stage refuses (one line)."""


@dataclass(frozen=True)
class SafetyConfig:
    margin: float = 0.02  #: rad kept clear of every position limit
    vel_scale: float = 0.9  #: fraction of VMAX used
    accel_per_s: float = 5.0  #: max acceleration = VMAX * accel_per_s (rad/s^2)
    max_segment_s: float = 5.0  #: longer holds between two frames are shortened
    blend_dt: float = 0.02  #: sampling of blend segments (s)
    min_blend_s: float = 0.3  #: shortest blend into / out of a trajectory

    @property
    def lower(self) -> np.ndarray:
        return LOWER + self.margin

    @property
    def upper(self) -> np.ndarray:
        return UPPER - self.margin

    @property
    def vmax(self) -> np.ndarray:
        return VMAX * self.vel_scale

    @property
    def amax(self) -> np.ndarray:
        return VMAX * self.accel_per_s


@dataclass
class SafeTrajectory:
    times: np.ndarray  #: (k,) from 0, strictly increasing
    angles: np.ndarray  #: (k, 12) inside the limits
    main_start: float  #: time the first input frame is reached
    main_end: float  #: time the last input frame is reached
    report: dict[str, Any] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    def sample(self, t: float) -> np.ndarray:
        """Linear interpolation at time ``t`` (held at both ends)."""
        if t <= 0.0 or len(self.times) == 1:
            return self.angles[0].copy()
        if t >= self.times[-1]:
            return self.angles[-1].copy()
        i = int(np.searchsorted(self.times, t, side="right"))
        t0, t1 = self.times[i - 1], self.times[i]
        w = (t - t0) / (t1 - t0)
        return self.angles[i - 1] + w * (self.angles[i] - self.angles[i - 1])


def min_jerk(s: np.ndarray) -> np.ndarray:
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s * s)


def blend_frames(q0: np.ndarray, q1: np.ndarray, cfg: SafetyConfig) -> tuple[np.ndarray, np.ndarray]:
    """Durations (m,) and frames (m, 12) of a minimum-jerk move q0 -> q1 (q1 last)."""
    d = np.abs(q1 - q0)
    if not np.any(d > 1e-12):
        return np.zeros(0), np.zeros((0, N_JOINTS))
    t = float(np.max(np.maximum(_MJ_PEAK_V * d / cfg.vmax, np.sqrt(_MJ_PEAK_A * d / cfg.amax))))
    t = max(t, cfg.min_blend_s)
    m = max(2, int(math.ceil(t / cfg.blend_dt)))
    s = np.arange(1, m + 1) / m
    frames = q0 + (q1 - q0) * min_jerk(s)[:, None]
    return np.full(m, t / m), frames


def _as_arrays(times: Any, angles: Any) -> tuple[np.ndarray, np.ndarray]:
    try:
        a = np.array(angles, dtype=float)
        t = np.array(times, dtype=float)
    except (TypeError, ValueError) as exc:
        raise SafetyError(f"angles/times are not numeric arrays: {exc}") from None
    if a.ndim != 2 or a.shape[1] != N_JOINTS:
        raise SafetyError(f"angles must be (n, {N_JOINTS}), got shape {a.shape}")
    if a.shape[0] == 0:
        raise SafetyError("a trajectory needs at least one frame")
    if t.ndim != 1 or t.shape[0] != a.shape[0]:
        raise SafetyError(f"need one time per frame: {t.shape} times for {a.shape[0]} frames")
    return t, a


def _repair_angles(a: np.ndarray, fallback: np.ndarray) -> int:
    """Hold the last finite value per joint (in place); returns the count repaired."""
    bad = ~np.isfinite(a)
    n_bad = int(bad.sum())
    if n_bad == 0:
        return 0
    n = a.shape[0]
    for j in np.nonzero(bad.any(axis=0))[0]:
        good = np.nonzero(~bad[:, j])[0]
        if good.size == 0:
            a[:, j] = fallback[j]
            continue
        idx = np.zeros(n, dtype=int)
        idx[good] = good
        idx = np.maximum.accumulate(idx)
        first = good[0]
        col = a[idx, j]
        col[:first] = a[first, j]
        a[:, j] = col
    return n_bad


def _durations(t: np.ndarray, cfg: SafetyConfig) -> tuple[np.ndarray, int, int]:
    with np.errstate(invalid="ignore", over="ignore"):
        d = np.diff(t)
    bad = ~np.isfinite(d) | (d < 0)
    n_bad = int(np.count_nonzero(bad | (d == 0)))
    d = np.where(bad, 0.0, d)
    long = d > cfg.max_segment_s
    d = np.where(long, cfg.max_segment_s, d)
    return d, n_bad, int(long.sum())


def _accel_ratio(d: np.ndarray, dq: np.ndarray, amax: np.ndarray) -> np.ndarray:
    """Per waypoint (m+1,) the worst |dv| / (amax * span) with both ends at rest.

    Interior span = the shorter neighbouring segment (x 0.999), so the parabolic
    corner blend of length |dv| / amax fits in the halves of both neighbours without
    touching the next corner's; the ends must reach speed within half a segment."""
    v = dq / d[:, None]
    zero = np.zeros((1, N_JOINTS))
    vv = np.vstack([zero, v, zero])
    dd = np.concatenate([[0.0], d, [0.0]])
    span = np.minimum(dd[1:], dd[:-1]) * 0.999
    span[0], span[-1] = d[0] / 2.0, d[-1] / 2.0
    acc = np.abs(vv[1:] - vv[:-1]) / span[:, None]
    return np.max(acc / amax, axis=1)


def _corner_blends(t: np.ndarray, q: np.ndarray, amax: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, int]:
    """Replace each interior corner whose velocity change needs longer than ``dt`` at
    amax by a parabolic blend (LSPB) sampled every ~dt: the stream then accelerates at
    most amax and cuts the corner by |dv| * tb / 8 instead of overshooting it."""
    if len(t) < 3:
        return t, q, 0
    v = np.diff(q, axis=0) / np.diff(t)[:, None]
    dv = v[1:] - v[:-1]
    tb_all = np.max(np.abs(dv) / amax, axis=1)
    corner = np.zeros(len(t), dtype=bool)
    corner[1:-1] = tb_all > dt
    n_c = int(corner.sum())
    if n_c == 0:
        return t, q, 0
    cap = 16 if n_c < 10_000 else 2  # absurd inputs: coarser blends, the player's guard does the rest
    tb = np.zeros(len(t))
    tb[1:-1] = tb_all
    nb = np.where(corner, np.clip(np.ceil(tb / dt), 2, cap), 0).astype(int)
    counts = np.where(corner, nb + 1, 1)
    rep = np.repeat(np.arange(len(t)), counts)
    start = np.concatenate([[0], np.cumsum(counts)[:-1]])
    k = np.arange(len(rep)) - start[rep]
    out_t, out_q = t[rep].copy(), q[rep].copy()
    m = corner[rep]
    w = rep[m]
    s = -tb[w] / 2.0 + k[m] * tb[w] / nb[w]
    v_in = v[w - 1]
    acc = dv[w - 1] / tb[w][:, None]
    out_t[m] = t[w] + s
    out_q[m] = q[w] + v_in * s[:, None] + 0.5 * acc * ((s + tb[w] / 2.0) ** 2)[:, None]
    return out_t, out_q, n_c


def _limit_accel(d: np.ndarray, dq: np.ndarray, amax: np.ndarray, rounds: int = 40) -> tuple[np.ndarray, float]:
    d = d.copy()
    for _ in range(rounds):
        r = _accel_ratio(d, dq, amax)
        over = np.nonzero(r > 1.0)[0]
        if over.size == 0:
            return d, 1.0
        k = np.minimum(np.sqrt(r[over]), 4.0) * (1.0 + 1e-9)
        s = np.ones(len(d) + 2)
        np.maximum.at(s, over, k)  # segment before waypoint i is d[i-1] -> s index i
        np.maximum.at(s, over + 1, k)
        d *= s[1:-1]
    worst = float(np.max(_accel_ratio(d, dq, amax)))
    if worst > 1.0:
        k = math.sqrt(worst) * (1.0 + 1e-6)
        return d * k, k
    return d, 1.0


def _pose(pose: Any, fill: np.ndarray) -> np.ndarray:
    """A (12,) pose with non-finite entries (or a wrong shape) replaced by ``fill``."""
    try:
        q = np.array(pose, dtype=float).reshape(N_JOINTS)
    except (TypeError, ValueError):
        return np.array(fill, dtype=float)
    return np.where(np.isfinite(q), q, fill)


def make_safe(
    times: Any,
    angles: Any,
    cfg: SafetyConfig = SafetyConfig(),
    start_pose: np.ndarray | None = None,
    end_pose: np.ndarray | None = None,
) -> SafeTrajectory:
    """The trajectory to send for (times, angles); see the module docstring."""
    t, a = _as_arrays(times, angles)
    n_in = len(t)
    zero = np.clip(np.zeros(N_JOINTS), cfg.lower, cfg.upper)
    fallback = np.clip(_pose(start_pose, zero), cfg.lower, cfg.upper) if start_pose is not None else zero
    report: dict[str, Any] = {"input_frames": n_in}
    report["nonfinite_repaired"] = _repair_angles(a, fallback)
    finite_t = t[np.isfinite(t)]
    report["input_duration_s"] = float(finite_t[-1] - finite_t[0]) if finite_t.size > 1 else 0.0
    clamped = np.clip(a, cfg.lower, cfg.upper)
    report["clamped_values"] = int(np.count_nonzero(clamped != a))
    a = clamped
    d, bad_t, long_t = _durations(t, cfg)
    report["times_repaired"] = bad_t
    report["segments_shortened"] = long_t

    pre_d, pre_q = np.zeros(0), np.zeros((0, N_JOINTS))
    if start_pose is not None:
        q0 = np.clip(_pose(start_pose, a[0]), cfg.lower, cfg.upper)
        pre_d, pre_q = blend_frames(q0, a[0], cfg)
        pre_q = np.vstack([q0[None, :], pre_q[:-1]]) if len(pre_q) else pre_q
    post_d, post_q = np.zeros(0), np.zeros((0, N_JOINTS))
    if end_pose is not None:
        q1 = np.clip(_pose(end_pose, a[-1]), cfg.lower, cfg.upper)
        post_d, post_q = blend_frames(a[-1], q1, cfg)
    # frames: pre_q (starts at q0, ends one step before a[0]), a, post_q (ends at q1)
    q = np.vstack([pre_q, a, post_q])
    seg = np.concatenate([pre_d, d, post_d])
    n_pre = len(pre_q)
    dq = np.diff(q, axis=0)
    need = np.max(np.abs(dq) / cfg.vmax, axis=1) * (1.0 + 1e-6)
    seg = np.maximum(seg, need)
    moving = np.any(dq != 0.0, axis=1)
    keep = moving | (seg >= _MIN_SEG)  # motionless instants carry nothing: merge them
    seg = np.where(keep, np.maximum(seg, _MIN_SEG), seg)
    main_idx = np.zeros(len(q), dtype=bool)
    main_idx[n_pre : n_pre + n_in] = True
    frame_keep = np.concatenate([[True], keep])
    q, main_idx = q[frame_keep], main_idx[frame_keep]
    seg = seg[keep]
    report["frames_merged"] = int(np.count_nonzero(~keep))
    if len(seg):
        seg, k = _limit_accel(seg, np.diff(q, axis=0), cfg.amax)
        report["uniform_slowdown"] = round(k, 6)
    out_t = np.concatenate([[0.0], np.cumsum(seg)])
    idx = np.nonzero(main_idx)[0]
    main_start, main_end = float(out_t[idx[0]]), float(out_t[idx[-1]])
    out_t, q, report["corners_blended"] = _corner_blends(out_t, q, cfg.amax, cfg.blend_dt)
    q = np.clip(q, cfg.lower, cfg.upper)
    report["output_frames"] = len(out_t)
    report["played_duration_s"] = float(out_t[-1])
    report["main_duration_s"] = main_end - main_start
    report["blend_in_s"] = main_start
    report["blend_out_s"] = float(out_t[-1]) - main_end
    bad = violations(
        out_t,
        q,
        limit_lower=cfg.lower - 1e-9,
        limit_upper=cfg.upper + 1e-9,
        vmax=VMAX,
        amax=cfg.amax * (1.0 + 1e-4),
        dt=cfg.blend_dt,
    )
    if any(bad.values()):
        raise SafetyError(f"internal: output still violates limits {bad}")
    return SafeTrajectory(out_t, q, main_start, main_end, report)


def violations(
    times: Any,
    angles: Any,
    limit_lower: np.ndarray = LOWER,
    limit_upper: np.ndarray = UPPER,
    vmax: np.ndarray = VMAX,
    amax: np.ndarray | None = None,
    dt: float = 0.02,
) -> dict[str, int]:
    """Counts of (frame, joint) positions outside the limits, and of (segment, joint)
    velocities / (waypoint, joint) accelerations above them, over the finite parts.

    Acceleration at a waypoint is its velocity change over the mean of the two
    segments, but never over less than one control period ``dt``: a trajectory is
    streamed at 1/dt, so a step in velocity takes at least one tick."""
    t = np.asarray(times, dtype=float)
    a = np.asarray(angles, dtype=float)
    amax = VMAX * SafetyConfig().accel_per_s if amax is None else amax
    out = {"nonfinite": int(np.count_nonzero(~np.isfinite(a)) + np.count_nonzero(~np.isfinite(t)))}
    with np.errstate(invalid="ignore"):
        out["position"] = int(np.count_nonzero((a < limit_lower) | (a > limit_upper)))
        out["velocity"] = 0
        out["acceleration"] = 0
        if len(t) < 2:
            return out
        d = np.diff(t)
        dq = np.diff(a, axis=0)
        ok = np.isfinite(d) & (d > 0)
        with np.errstate(divide="ignore", over="ignore"):
            v = dq / np.where(ok, d, 1.0)[:, None]
        v = np.where(ok[:, None], v, np.where(dq != 0, np.inf, 0.0))
        v = np.where(np.isnan(v), 0.0, v)
        out["velocity"] = int(np.count_nonzero(np.abs(v) > vmax))
        if len(d) >= 2:
            span = np.maximum((d[1:] + d[:-1]) / 2.0, dt)
            with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
                acc = np.abs(v[1:] - v[:-1]) / span[:, None]
            acc = np.where(np.isnan(acc), 0.0, acc)
            out["acceleration"] = int(np.count_nonzero(acc > amax))
    return out


def track(
    pose: np.ndarray, vel: np.ndarray, target: np.ndarray, v_ref: np.ndarray, dt: float, cfg: SafetyConfig
) -> np.ndarray:
    """The last guard on the 50 Hz stream: the next position from ``pose`` (moving at
    ``vel``) towards ``target`` (moving at ``v_ref``, the plan's own velocity) with
    |v| <= vmax and |dv/dt| <= amax. A smooth plan is followed exactly (the feed-forward
    is its velocity); a corner sharper than amax allows (coarse keyframes, a cross-fade)
    is rounded, approaching the plan again on a braking curve so it does not overshoot,
    and never so fast towards a limit that braking at amax could not stop before it."""
    err = target - pose - v_ref * dt  # distance from the plan, ahead of this tick's feed-forward
    corr = np.sign(err) * np.minimum(np.abs(err) / dt, np.sqrt(cfg.amax * np.abs(err)))
    dv = cfg.amax * dt
    v = np.clip(np.clip(v_ref + corr, vel - dv, vel + dv), -cfg.vmax, cfg.vmax)
    h = cfg.amax * dt  # discrete stopping distance <= v^2 / 2a + v dt
    v_up = -h + np.sqrt(h * h + 2.0 * cfg.amax * np.maximum(cfg.upper - pose, 0.0))
    v_down = -h + np.sqrt(h * h + 2.0 * cfg.amax * np.maximum(pose - cfg.lower, 0.0))
    return np.clip(pose + np.clip(v, -v_down, v_up) * dt, cfg.lower, cfg.upper)


def with_blend_in(plan: SafeTrajectory, start_pose: np.ndarray, cfg: SafetyConfig = SafetyConfig()) -> SafeTrajectory:
    """``plan`` (made without a start pose) preceded by a blend from ``start_pose`` into
    its first frame: the part of planning that needs where the arm is when the gesture
    starts, a few dozen frames whatever the gesture's length. The blend ends at rest and
    ``plan`` starts from rest (both are checked by ``make_safe``), so where they meet the
    stream accelerates within amax as well."""
    pre = make_safe(np.zeros(1), plan.angles[:1], cfg, start_pose=start_pose)
    if len(pre.times) == 1:
        return plan
    shift = pre.duration
    times = np.concatenate([pre.times[:-1], plan.times + shift])
    angles = np.vstack([pre.angles[:-1], plan.angles])
    report = dict(plan.report)
    report.update(
        output_frames=len(times),
        played_duration_s=float(times[-1]),
        blend_in_s=shift + float(plan.report.get("blend_in_s", 0.0)),
    )
    return SafeTrajectory(times, angles, plan.main_start + shift, plan.main_end + shift, report)
