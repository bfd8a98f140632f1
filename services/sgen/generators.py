"""Gesture generators behind one small interface, chosen by name (style.md #1).

A generator takes a :class:`GestureRequest` (one sentence: id, text, int16 audio,
sample rate, duration, seed) and returns a ``Generated`` trajectory on [0, duration]
inside the limits and below VMAX. ``embedded`` runs services.sgen.embedded on the
CPU; ``bvh-folder`` hands the sentence to an external generator (HANDOFF.md),
waits for its BVH, retargets it (services.sgen.retarget) and fits it to the
sentence; on timeout or a bad BVH it falls back to the embedded gesture (setting
``fallback_embedded``) and says so in ``info``.
"""

from __future__ import annotations

import logging
import threading
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from services.sgen.config import Settings
from services.sgen.embedded import EmbeddedOptions, Generated, generate
from services.sgen.handoff import BVHInbox, write_request
from services.sgen.prosody import AudioError

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class GestureRequest:
    utterance_id: str
    text: str
    audio: np.ndarray  #: int16 mono of exactly the sentence
    sample_rate: int
    duration: float  #: t1 - t0
    seed: int
    robot: str = "pepper1"
    t0: float = 0.0
    t1: float = 0.0


class Generator(Protocol):
    name: str

    def generate(self, req: GestureRequest) -> Generated: ...


def seed_for(utterance_id: str, fixed: int | None) -> int:
    """The settings' seed, else a stable one from the utterance id (replays repeat)."""
    return int(fixed) if fixed is not None else zlib.crc32(utterance_id.encode()) & 0x7FFFFFFF


class EmbeddedGenerator:
    name = "embedded"

    def __init__(self, settings: Settings):
        self.opts = EmbeddedOptions(rate_hz=settings.rate_hz, amplitude=settings.amplitude)

    def generate(self, req: GestureRequest) -> Generated:
        try:
            return generate(req.audio, req.sample_rate, req.text, seed=req.seed, duration=req.duration, opts=self.opts)
        except AudioError as exc:  # unusable audio: a calm rest over the sentence, and say why
            log.warning("%s: %s; resting through the sentence", req.utterance_id, exc)
            g = generate(np.zeros(0, np.int16), 16000, req.text, seed=req.seed, duration=req.duration, opts=self.opts)
            g.info["audio_error"] = str(exc)
            return g


class BVHFolderGenerator:
    """An external generator's BVH, from the hand-off folder or the bus inbox."""

    name = "bvh-folder"

    def __init__(self, settings: Settings, inbox: BVHInbox, stop: threading.Event | None = None):
        self.settings = settings
        self.inbox = inbox
        self.stop = stop
        self.fallback = EmbeddedGenerator(settings)

    def _fallback(self, req: GestureRequest, reason: str) -> Generated:
        if not self.settings.fallback_embedded:
            raise RuntimeError(reason)
        log.warning("%s: %s; using the embedded gesture", req.utterance_id, reason)
        g = self.fallback.generate(req)
        g.info.update({"fallback": reason, "requested": self.name})
        return g

    def generate(self, req: GestureRequest) -> Generated:
        from services.sgen.bvh import BVHError, parse_bvh
        from services.sgen.retarget import RetargetOptions, retarget_motion
        from services.sgen.shaping import finish, fit_to_duration

        s = self.settings
        if s.write_requests:
            write_request(
                s.handoff_dir, req.utterance_id, req.text, req.audio, req.sample_rate, req.t0, req.t1, req.robot
            )
        try:
            got = self.inbox.wait(req.utterance_id, s.bvh_timeout_s, s.poll_s, self.stop, robot=req.robot)
            if got is None:
                return self._fallback(req, f"no BVH within {s.bvh_timeout_s:g} s")
            text, origin = got
            try:
                motion = parse_bvh(text)
                r = retarget_motion(
                    motion, RetargetOptions(skeleton=s.skeleton, rate_hz=None if s.every else s.rate_hz, every=s.every)
                )
            except BVHError as exc:
                return self._fallback(req, f"bad BVH from {origin}: {exc}")
            times, angles = fit_to_duration(r.times, r.angles, req.duration, s.rate_hz)
            angles, limited = finish(times, angles)
            info = {
                "generator": self.name,
                "seed": req.seed,
                "origin": origin,
                **r.info,
                "bvh_duration_s": round(motion.duration, 3),
                "velocity_limited_frames": limited,
            }
            return Generated(times, angles, info)
        finally:
            self.inbox.clean(req.utterance_id)


FACTORIES: dict[str, Callable[[Settings, BVHInbox, threading.Event | None], Generator]] = {
    "embedded": lambda s, _inbox, _stop: EmbeddedGenerator(s),
    "bvh-folder": BVHFolderGenerator,
}


def make_generator(settings: Settings, inbox: BVHInbox, stop: threading.Event | None = None) -> Generator:
    try:
        factory = FACTORIES[settings.generator]
    except KeyError:
        raise ValueError(f"unknown generator {settings.generator!r}; accepted: {', '.join(FACTORIES)}") from None
    return factory(settings, inbox, stop)
