"""sgen node: a co-speech gesture for every sentence that is not consent or instruction.

CONTRACT
  reads   medgest/<robot>/asr/utterance   Utterance (utterance_id, text, t0, t1, int16 audio of
                                          exactly the sentence at sample_rate); cached by id
          medgest/<robot>/gsd/label       Label (utterance_id, label); NEITHER and UNKNOWN are served,
                                          CONSENT / INSTRUCTION ignored; a label may come first and
                                          waits pending_label_s for its utterance
          medgest/<robot>/sgen/bvh/<id>   (generator bvh-folder, bvh_bus) raw UTF-8 BVH text of an
                                          external generator for utterance <id> (HANDOFF.md)
  writes  medgest/<robot>/sgen/trajectory  Trajectory(source="sgen", utterance_id, times 0..t1-t0 at
                                          rate_hz, angles n x 12 inside the limits and below VMAX,
                                          info {generator, seed, label, strokes/gestures or skeleton,
                                          origin, fallback...})
          medgest/<robot>/state/sgen      ServiceState (counters: received.*, published.*, rejected,
                                          generate_failed, busy_max_ms: the longest job; info:
                                          generator, cached, pending_labels, labels_ignored,
                                          labels_pending, labels_expired, duplicates)
          <handoff_dir>/<id>.wav, <id>.json  (generator bvh-folder, write_requests) the request
  settings  services.sgen.config.Settings ([sgen] table, MEDGEST_SGEN__*, --set): generator
          (embedded | bvh-folder), seed, rate_hz, amplitude, max_cached_utterances,
          pending_label_s, handoff_dir, write_requests, keep_files, bvh_timeout_s, bvh_bus,
          fallback_embedded, skeleton, every, poll_s, state_period_s

Generation runs in one worker thread, in label order, so a slow external generator
never blocks the bus callbacks. Undecodable or malformed messages are rejected and
counted by the bus; a BVH on the bus that is empty, too big or not UTF-8 is rejected
and counted here (a bad BVH *file* is the generator's fault: fallback + logged).
"""

from __future__ import annotations

import logging
import queue
import threading

from common import keys
from common.bus import Bus
from common.messages import Label, Utterance
from common.service import StatePublisher, from_queue, start_worker
from services.sgen.config import Settings
from services.sgen.core import Job, SgenCore
from services.sgen.generators import Generator, make_generator
from services.sgen.handoff import BVH_STREAM, MAX_BVH_BYTES, BVHInbox, inbox_key

log = logging.getLogger(__name__)


def bvh_key(robot: str, utterance_id: str = "*") -> str:
    """medgest/<robot>/sgen/bvh/<utterance_id> (``*``: every utterance)."""
    return f"{keys.PREFIX}/{keys.check_robot(robot, allow_any=True)}/{BVH_STREAM}/{utterance_id}"


def _generate(core: SgenCore, gen: Generator, bus: Bus, job: Job) -> None:
    traj = core.trajectory(job, gen)
    bus.publish(keys.SGEN_TRAJECTORY, traj)
    log.info(
        "gesture for %s (%s, %s): %d frames over %.2f s",
        job.utterance.utterance_id,
        job.label.label.value,
        traj.info.get("generator"),
        len(traj.times),
        float(traj.times[-1]),
    )


def serve(settings: Settings, bus: Bus, stop: threading.Event) -> SgenCore:
    """Subscribe and run until ``stop`` is set; returns the core (for tests)."""
    core = SgenCore(settings)
    lock = threading.Lock()
    jobs: queue.Queue = queue.Queue()
    inbox = BVHInbox(
        settings.handoff_dir if settings.generator == "bvh-folder" else None,
        max_items=settings.max_cached_utterances,
        keep_files=settings.keep_files,
    )
    gen = make_generator(settings, inbox, stop)

    def on_utterance(msg: Utterance) -> None:
        with lock:
            job = core.on_utterance(msg)
        if job:
            jobs.put(job)

    def on_label(msg: Label) -> None:
        with lock:
            job = core.on_label(msg)
        if job:
            jobs.put(job)

    def on_bvh(sample) -> None:
        key = str(sample.key_expr)
        parts = key.split("/")  # medgest/<robot>/sgen/bvh/<utterance_id>
        robot, uid = parts[1], "/".join(parts[4:])
        payload = sample.payload.to_bytes()
        if not payload or len(payload) > MAX_BVH_BYTES:
            bus.reject(BVH_STREAM, f"BVH payload of {len(payload)} bytes on {key}")
            return
        try:
            text = payload.decode("utf-8")
        except UnicodeDecodeError:
            bus.reject(BVH_STREAM, f"BVH on {key} is not UTF-8 text")
            return
        if not text.lstrip().upper().startswith("HIERARCHY"):
            bus.reject(BVH_STREAM, f"payload on {key} is not a BVH (no HIERARCHY)")
            return
        bus.count(f"received.{BVH_STREAM}")
        inbox.put(inbox_key(robot, uid), text, origin=key)

    worker = start_worker(
        "sgen-gen",
        from_queue(jobs),
        lambda job: _generate(core, gen, bus, job),
        bus,
        stop,
        describe=lambda job: f"gesture for {job.utterance.utterance_id}",
        logger=log,
        errors="generate_failed",
    )
    bus.subscribe(keys.UTTERANCE, Utterance, on_utterance)
    bus.subscribe(keys.LABEL, Label, on_label)
    if settings.generator == "bvh-folder" and settings.bvh_bus:
        bus.subscribe_raw(bvh_key(bus.robot), on_bvh)

    def extra() -> dict:
        with lock:
            return {"generator": gen.name, **core.stats()}

    StatePublisher(bus, settings.state_period_s, extra).start(stop)
    log.info("sgen serving with the %s generator", gen.name)
    stop.wait()
    worker.join(2.0)
    return core


def run(settings: Settings, bus: Bus, stop: threading.Event) -> None:
    serve(settings, bus, stop)
