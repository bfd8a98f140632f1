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

from common import keys
from common.bus import Bus
from common.messages import CameraFrame, Label
from common.service import Latest, StatePublisher, from_queue, start_worker
from services.mimic.config import Settings
from services.mimic.core import MIMIC_LABELS, Estimator, FrameRejected, MimicCore

log = logging.getLogger(__name__)


def _pose(core: MimicCore, bus: Bus, frame: CameraFrame) -> None:
    try:
        core.process_frame(frame)
    except FrameRejected as exc:
        bus.reject(keys.CAMERA, str(exc))


def _trajectory(core: MimicCore, bus: Bus, label: Label) -> None:
    traj = core.trajectory_for(label)
    if traj is None:
        return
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
    slot: Latest[CameraFrame] = Latest()
    labels: queue.Queue = queue.Queue()

    def on_label(msg: Label) -> None:
        if msg.label in MIMIC_LABELS:
            labels.put(msg)
        else:
            bus.count("labels_ignored")

    workers = [
        start_worker(
            "mimic-pose",
            slot.take,
            lambda frame: _pose(core, bus, frame),
            bus,
            stop,
            describe=lambda frame: f"pose on frame {frame.seq}",
            logger=log,
            errors="pose_errors",
            busy="pose_max_ms",
        ),
        start_worker(
            "mimic-label",
            from_queue(labels),
            lambda label: _trajectory(core, bus, label),
            bus,
            stop,
            describe=lambda label: f"trajectory for {label.utterance_id}",
            logger=log,
            errors="trajectory_errors",
        ),
    ]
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
