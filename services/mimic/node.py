"""mimic node: the clinician's gesture from the camera, as a trajectory per sentence.

CONTRACT
  reads   medgest/<robot>/camera/frame   CameraFrame (uint8 RGB (h, w, 3), t = capture time)
          medgest/<robot>/gsd/label      Label (utterance_id, label, t0, t1)
  writes  medgest/<robot>/mimic/trajectory  Trajectory(source="mimic", times 0..t1-t0, angles n x 12,
                                            info {method, frames, frames_with_person, keyframes, ...})
          medgest/<robot>/state/mimic    ServiceState (counters + pose fps, buffer; busy_max_ms /
                                         pose_max_ms: the longest one label / frame kept its worker)
  settings  services.mimic.config.Settings ([mimic] table, MEDGEST_MIMIC__*, --set)

Frames are estimated continuously as they arrive (a worker takes the newest frame;
older unprocessed ones are skipped, as the camera QoS keeps only the latest) into a
ring buffer indexed by frame time. For each CONSENT or INSTRUCTION label the
trajectory of [t0, t1] is cut from the buffer (after waiting, bounded by
wait_for_frames_s, for frames up to t1; not at all when t1 lies further ahead of the
latest frame than that) and published; a window without a person
gives a hold-the-neutral-pose trajectory with frames_with_person=0. NEITHER and
UNKNOWN labels are ignored. Frames whose time is not after the last one, or more than
``frame_jump_s`` after it, are rejected and counted (services.mimic.timeline: one frame
stamped t = 1e12 blinds nothing); ``reanchor_frames`` such frames in a row that agree
with one another start a new timeline (a camera clock that really changed), counted as
``timeline_reanchored``. Undecodable or malformed messages are rejected by the bus.
"""

from __future__ import annotations

import logging
import queue
import threading
import time

from common import keys
from common.bus import Bus
from common.messages import CameraFrame, Label
from common.service import StatePublisher
from services.mimic.config import Settings
from services.mimic.core import MIMIC_LABELS, Estimator, FrameRejected, MimicCore

log = logging.getLogger(__name__)


class _Latest:
    """A one-slot mailbox: put replaces the unread item (counted as skipped)."""

    def __init__(self) -> None:
        self._item: CameraFrame | None = None
        self._cv = threading.Condition()
        self.skipped = 0

    def put(self, item: CameraFrame) -> None:
        with self._cv:
            if self._item is not None:
                self.skipped += 1
            self._item = item
            self._cv.notify()

    def take(self, timeout: float) -> CameraFrame | None:
        with self._cv:
            self._cv.wait_for(lambda: self._item is not None, timeout)
            item, self._item = self._item, None
            return item


def _note_busy(bus: Bus, name: str, t0: float) -> None:
    """The longest time one message kept a worker, in the ServiceState counters."""
    ms = int((time.perf_counter() - t0) * 1000.0)
    if ms > bus.counters[name]:
        bus.counters[name] = ms


def _pose_loop(core: MimicCore, slot: _Latest, bus: Bus, stop: threading.Event) -> None:
    while not stop.is_set():
        frame = slot.take(0.1)
        if frame is None:
            continue
        t0 = time.perf_counter()
        try:
            core.process_frame(frame)
            _note_busy(bus, "pose_max_ms", t0)
        except FrameRejected as exc:
            bus.reject(keys.CAMERA, str(exc))
        except Exception:
            bus.counters["pose_errors"] += 1
            log.exception("pose on frame %d failed", frame.seq)


def _label_loop(core: MimicCore, labels: queue.Queue, bus: Bus, stop: threading.Event) -> None:
    while not stop.is_set():
        try:
            label = labels.get(timeout=0.1)
        except queue.Empty:
            continue
        t0 = time.perf_counter()
        try:
            traj = core.trajectory_for(label)
            _note_busy(bus, "busy_max_ms", t0)
            if traj is None:
                continue
            bus.publish(keys.MIMIC_TRAJECTORY, traj)
            log.info(
                "trajectory for %s (%s): %d keyframes over %.2f s, %d/%d frames with a person",
                label.utterance_id,
                label.label.value,
                len(traj.times),
                float(traj.times[-1]),
                traj.info["frames_with_person"],
                traj.info["frames"],
            )
        except Exception:
            bus.counters["trajectory_errors"] += 1
            log.exception("trajectory for %s failed", label.utterance_id)


def serve(
    settings: Settings,
    bus: Bus,
    stop: threading.Event,
    estimator: Estimator | None = None,
    core: MimicCore | None = None,
) -> MimicCore:
    """Subscribe and run until ``stop``, around ``core`` (or a new one on ``estimator``)."""
    if core is None:
        if estimator is None:
            raise ValueError("serve needs an estimator or a core")
        core = MimicCore(settings, estimator)
    slot = _Latest()
    labels: queue.Queue = queue.Queue()

    def on_label(msg: Label) -> None:
        if msg.label in MIMIC_LABELS:
            labels.put(msg)
        else:
            bus.counters["labels_ignored"] += 1

    workers = [
        threading.Thread(target=_pose_loop, args=(core, slot, bus, stop), name="mimic-pose", daemon=True),
        threading.Thread(target=_label_loop, args=(core, labels, bus, stop), name="mimic-label", daemon=True),
    ]
    for w in workers:
        w.start()
    bus.subscribe(keys.CAMERA, CameraFrame, slot.put)
    bus.subscribe(keys.LABEL, Label, on_label)
    StatePublisher(bus, settings.state_period_s, lambda: {**core.stats(), "frames_skipped": slot.skipped}).start(stop)
    stop.wait()
    for w in workers:
        w.join(2.0)
    return core


def run(settings: Settings, bus: Bus, stop: threading.Event) -> None:
    from services.mimic.pose import PoseEstimator

    with PoseEstimator(max_width=settings.max_width) as est:
        log.info("pose model loaded (MediaPipe BlazePose full, video mode)")
        serve(settings, bus, stop, est)
