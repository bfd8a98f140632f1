"""The demo's film: a deterministic function of its recording (and the camera clip).

``read_script(recording.mcap)`` gathers what happened: each sentence (text, when it was
said, its label, which path moved the robot, when its gesture and its speech started)
and the angles the arbiter sent. ``film(script, out)`` draws it at 1280x720 from the
front three-quarter view: the robot on the left, a caption per sentence (text, label,
path), the clinician's camera at the top right while a mimic sentence is said and
re-enacted, and as the sound track the speech (the robot's, at the start recorded in
its outcome, over the clinician's quieter; the clinician's alone when the robot did not
speak). Same recording in, same frames out.
"""

from __future__ import annotations

import logging
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from common.codec import decode
from common.messages import AudioChunk, Label, Outcome, Trajectory, Utterance
from common.recording import read
from services.motion.render import (
    Encoder,
    Renderer,
    View,
    background,
    blend,
    ffmpeg_exe,
    sample,
    text_box,
    timeline,
)

log = logging.getLogger(__name__)
RATE = 16000
CLINICIAN_UNDER_ROBOT = 0.35  #: the clinician's gain when the robot speaks too
PATHS = {
    "mimic": "mimic: the clinician's own gesture, re-enacted",
    "sgen": "sgen: a co-speech gesture made from the audio",
    "rest": "rest: no gesture",
}


@dataclass
class Said:
    uid: str
    text: str
    t0: float  #: capture clock (unix s)
    t1: float
    audio: np.ndarray
    rate: int
    label: str = ""
    source: str = ""
    status: str = ""
    reason: str = ""
    gesture: tuple[float, float] | None = None  #: unix start, end of what the arbiter sent
    speech_start: float | None = None


@dataclass
class Script:
    said: list[Said]
    sent: list[Trajectory]
    audio: list[tuple[float, np.ndarray, int]] = field(default_factory=list)  #: (t0, samples, rate) chunks


def _stream(topic: str) -> str:
    return topic.split("/", 2)[2] if topic.count("/") >= 2 else topic


def read_script(path: str | Path) -> Script:
    said: dict[str, Said] = {}
    labels: dict[str, Label] = {}
    outcomes: dict[str, Outcome] = {}
    sent: list[Trajectory] = []
    audio: list[tuple[float, np.ndarray, int]] = []
    for rec in read(path):
        stream = _stream(rec.key)
        if stream == "audio/chunk":
            a = decode(rec.payload, AudioChunk)
            audio.append(
                (
                    a.t0,
                    np.asarray(a.samples if a.samples.dtype == np.int16 else a.as_float() * 32767, np.int16),
                    a.sample_rate,
                )
            )
        elif stream == "asr/utterance":
            u = decode(rec.payload, Utterance)
            said.setdefault(u.utterance_id, Said(u.utterance_id, u.text, u.t0, u.t1, u.audio, u.sample_rate))
        elif stream == "gsd/label":
            lab = decode(rec.payload, Label)
            labels.setdefault(lab.utterance_id, lab)
        elif stream == "motion/outcome":
            o = decode(rec.payload, Outcome)
            outcomes.setdefault(o.utterance_id, o)
        elif stream == "motion/sent":
            sent.append(decode(rec.payload, Trajectory))
    for uid, s in said.items():
        if uid in labels:
            s.label = labels[uid].label.value
        oc = outcomes.get(uid)
        if oc is not None:
            s.source, s.status, s.reason = oc.source or "", oc.status, oc.reason
            s.speech_start = oc.speech_start
    for m in sent:
        sd = said.get(m.utterance_id)
        if sd is not None and len(m.times):
            t = float(m.info.get("t_start", 0.0))
            sd.gesture = (t, t + float(m.times[-1]))
            sd.source = sd.source or m.source
    order = sorted(said.values(), key=lambda s: (s.t0, s.uid))
    return Script(order, sent, sorted(audio, key=lambda a: a[0]))


# -- the picture --------------------------------------------------------------------
def caption(s: Said, width: int) -> np.ndarray:
    px = max(10, width // 26)
    path = PATHS.get(s.source, s.source or "no gesture")
    status = "" if s.status in ("executed", "") else f" - {s.status}: {s.reason}"
    lines = [
        (f"\u201c{s.text}\u201d", int(px * 1.25), True),
        (f"{s.label or 'no label'}  \u00b7  {path}{status}", px, False),
    ]
    return text_box(lines, width)


def active(said: list[Said], t: float) -> Said | None:
    """Whose caption is up at ``t``: the sentence whose gesture plays, else the one being
    said (or waiting for its gesture), else the last one for a second after it ended."""
    playing = [s for s in said if s.gesture and s.gesture[0] <= t <= s.gesture[1]]
    if playing:
        return playing[-1]
    waiting = [
        s for s in said if s.t0 <= t and (s.gesture is None and t <= s.t1 + 1.0 or s.gesture and t < s.gesture[0])
    ]
    if waiting:
        return waiting[-1]
    ended = [s for s in said if s.gesture and s.gesture[1] < t <= s.gesture[1] + 1.0]
    return ended[-1] if ended else None


def camera_frames(video: Path, width: int, height: int) -> tuple[np.ndarray, float]:
    """Every frame of the clinician's clip at (width, height), and its frame rate."""
    probe = subprocess.run(
        [ffmpeg_exe(), "-hide_banner", "-i", str(video)], capture_output=True, text=True
    ).stderr  # ffmpeg prints the stream's fps and exits 1 without an output
    fps = 25.0
    for tok in probe.split(","):
        if tok.strip().endswith(" fps"):
            fps = float(tok.strip().split()[0])
            break
    cmd = [ffmpeg_exe(), "-v", "error", "-i", str(video), "-vf", f"scale={width}:{height}:flags=bicubic"]
    cmd += ["-f", "rawvideo", "-pix_fmt", "rgb24", "-"]
    raw = subprocess.run(cmd, capture_output=True, check=True).stdout
    return np.frombuffer(raw, np.uint8).reshape(-1, height, width, 3), fps


def soundtrack(script: Script, t0: float, duration: float) -> np.ndarray:
    out = np.zeros(int(round(duration * RATE)), np.float32)

    def put(at: float, pcm: np.ndarray, rate: int, gain: float) -> None:
        x: np.ndarray = np.asarray(pcm, np.float32)
        if rate != RATE:
            x = np.interp(np.arange(int(len(x) * RATE / rate)) * rate / RATE, np.arange(len(x)), x)
        i = int(round((at - t0) * RATE))
        if i < 0:
            x, i = x[-i:], 0
        n = max(0, min(len(x), len(out) - i))
        out[i : i + n] += gain * x[:n]

    robot = [s for s in script.said if s.speech_start is not None and len(s.audio)]
    for at, pcm, rate in script.audio:
        put(at, pcm, rate, CLINICIAN_UNDER_ROBOT if robot else 1.0)
    for s in robot:
        assert s.speech_start is not None
        put(s.speech_start, s.audio, s.rate, 1.0)
    return np.clip(out, -32768, 32767).astype(np.int16)


def film(
    script: Script,
    out: str | Path,
    camera: Path | None = None,
    camera_start: float | None = None,
    fps: int = 25,
    width: int = 1280,
    height: int = 720,
    workers: int = 0,
    preset: str = "ultrafast",
    scale: float = 0.7,
) -> dict:
    """Write the film; returns {"frames", "duration_s", "path"}."""
    if not script.sent:
        raise ValueError("the recording holds no sent trajectory: nothing moved")
    times, angles = timeline(script.sent)
    g0 = min(float(m.info.get("t_start", 0.0)) for m in script.sent if len(m.times))
    starts = [g0] + [s.t0 for s in script.said] + [a[0] for a in script.audio[:1]]
    t0 = min(starts) - 0.3
    ends = [g0 + float(times[-1])] + [s.t1 for s in script.said]
    ends += [a[0] + len(a[1]) / a[2] for a in script.audio[-1:]]
    duration = max(ends) - t0 + 0.8
    # the timeline's poses on the film's clock (the first pose held before, the last after)
    poses = sample(np.concatenate([[0.0], times + (g0 - t0)]), np.vstack([angles[:1], angles]), fps, duration)
    view = View(width=width, height=height, shift_x=-0.42, scale=scale)
    margin = max(8, width // 50)
    col_x = int(width * 0.55)  # the right-hand column: camera, then caption
    pw = ((width - col_x - margin) // 2) * 2
    ph = (int(pw * 9 / 16) // 2) * 2
    cam, cam_fps = camera_frames(camera, pw, ph) if camera is not None else (None, 25.0)
    cam_t0 = camera_start if camera_start is not None else (script.audio[0][0] if script.audio else t0)
    label_px = max(10, width // 64)
    cam_label = text_box([("clinician's camera", label_px, False)], pw, pad=4)
    cap_y = margin + ph + cam_label.shape[0] + margin
    bg = background(view)
    sets: dict[str, np.ndarray] = {}  # the set with a sentence's caption, drawn once per sentence
    for s in script.said:
        img = bg.copy()
        blend(img, caption(s, pw), col_x, cap_y)
        sets[s.uid] = img
    at = [active(script.said, t0 + i / fps) for i in range(len(poses))]
    audio = soundtrack(script, t0, len(poses) / fps)
    with Renderer(view, workers) as r, Encoder(out, width, height, fps, audio=audio, rate=RATE, preset=preset) as enc:
        frames = r.frames(poses, lambda i: bg if at[i] is None else sets[at[i].uid])  # type: ignore[union-attr]
        for i, frame in enumerate(frames):
            cur = at[i]
            if cam is not None and cur is not None and cur.source == "mimic":
                k = int(np.floor((t0 + i / fps - cam_t0) * cam_fps)) % len(cam)
                frame[margin : margin + ph, col_x : col_x + pw] = cam[k]
                blend(frame, cam_label, col_x, margin + ph)
            enc.write(frame)
    log.info("film: %d frames, %.1f s -> %s", len(poses), len(poses) / fps, out)
    return {"frames": len(poses), "duration_s": len(poses) / fps, "path": str(out)}
