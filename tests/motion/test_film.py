"""The demo's film is a deterministic function of its recording: the same MCAP gives
the same frames; captions, the clinician's camera and the speech are where they belong."""

import hashlib
import subprocess

import numpy as np
import pytest

from apps.demo.film import active, film, read_script
from common import keys
from common.codec import encode
from common.joints import REST_POSE
from common.messages import AudioChunk, Label, Outcome, SpeechAct, Trajectory, Utterance
from common.paths import shared_data
from common.recording import McapRecorder
from tests.media import video_frame

T0 = 1_800_000_000.0
RATE = 16000


def _tone(seconds, f=300.0):
    t = np.arange(int(seconds * RATE)) / RATE
    return (0.3 * np.sin(2 * np.pi * f * t) * 32767).astype(np.int16)


def _gesture(duration, amp):
    t = np.linspace(0, duration, int(duration * 50) + 1)
    a = np.tile(REST_POSE, (len(t), 1))
    a[:, 6] = REST_POSE[6] - amp * np.sin(np.pi * t / duration)
    return t, a


def _recording(path, speech=True):
    rec = McapRecorder(path)
    k = lambda s: keys.key("pepper1", s)  # noqa: E731
    track = np.zeros(int(6 * RATE), np.int16)
    spans = [
        ("u0", "Take a deep breath in for me", SpeechAct.INSTRUCTION, "mimic", 0.5, 1.7),
        ("u1", "How long has it hurt?", SpeechAct.NEITHER, "sgen", 3.0, 4.0),
    ]
    for n, (*_, a, b) in enumerate(spans):  # the clinician says each sentence into the microphone
        track[int(a * RATE) : int(a * RATE) + int((b - a) * RATE)] = _tone(b - a, 200 + 100 * n)
    for i in range(0, len(track), 8000):
        chunk = AudioChunk(
            robot="pepper1", seq=i // 8000, t0=T0 + i / RATE, sample_rate=RATE, samples=track[i : i + 8000]
        )
        rec.add(k(keys.AUDIO), encode(chunk), int((T0 + i / RATE) * 1e9))
    for n, (uid, text, act, src, a, b) in enumerate(spans):
        audio = _tone(b - a, 200 + 100 * n)
        u = Utterance(
            robot="pepper1", utterance_id=uid, seq=n, text=text, t0=T0 + a, t1=T0 + b, confidence=0.9, audio=audio
        )
        rec.add(k(keys.UTTERANCE), encode(u), int((T0 + b) * 1e9))
        lab = Label(
            robot="pepper1",
            utterance_id=uid,
            label=act,
            confidence=0.9,
            backend="test",
            latency_ms=1,
            t0=T0 + a,
            t1=T0 + b,
        )
        rec.add(k(keys.LABEL), encode(lab), int((T0 + b + 0.1) * 1e9))
        t, q = _gesture(b - a + 0.6, 1.0 if src == "mimic" else 0.5)
        start = T0 + b + 0.3
        sent = Trajectory(robot="pepper1", utterance_id=uid, source=src, times=t, angles=q, info={"t_start": start})
        rec.add(k(keys.MOTION_SENT), encode(sent), int((start + t[-1]) * 1e9))
        extra = {"speech_start": start + 0.3, "gesture_start": start + 0.3, "speech_offset_ms": 0.0} if speech else {}
        o = Outcome(robot="pepper1", utterance_id=uid, status="executed", label=act, source=src, **extra)
        rec.add(k(keys.MOTION_OUTCOME), encode(o), int((start + t[-1]) * 1e9))
    rec.close()


def _framemd5(path):
    out = subprocess.run(
        ["ffmpeg", "-v", "error", "-i", str(path), "-map", "0:v", "-f", "framemd5", "-"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return [ln.split(",")[-1].strip() for ln in out.splitlines() if not ln.startswith("#")]


def _frame(path, at, w=320, h=180):
    return video_frame(path, at, w, h)


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    path = tmp_path_factory.mktemp("film") / "recording.mcap"
    _recording(path)
    return path


def test_the_script_read_back(recording):
    s = read_script(recording)
    assert [x.uid for x in s.said] == ["u0", "u1"]
    assert s.said[0].label == "INSTRUCTION" and s.said[0].source == "mimic" and s.said[1].source == "sgen"
    assert s.said[0].gesture[0] == pytest.approx(T0 + 2.0) and s.said[0].speech_start == pytest.approx(T0 + 2.3)
    assert len(s.audio) == 12 and len(s.sent) == 2
    assert active(s.said, T0 + 1.0).uid == "u0" and active(s.said, T0 + 3.5).uid == "u0"  # its gesture plays
    assert active(s.said, T0 + 0.2) is None


@pytest.mark.slow
def test_same_recording_same_frames(recording, tmp_path):
    video = shared_data("video", "raise_arm_thumbs_up.mp4")
    a, b = tmp_path / "a.mp4", tmp_path / "b.mp4"
    info = film(read_script(recording), a, camera=video, width=320, height=180, workers=1)
    film(read_script(recording), b, camera=video, width=320, height=180, workers=2)
    ha, hb = _framemd5(a), _framemd5(b)
    assert len(ha) == info["frames"] and ha == hb
    assert len(set(ha)) > 20  # the picture changes: the robot moves, captions come and go
    assert hashlib.sha256(a.read_bytes()).digest() == hashlib.sha256(b.read_bytes()).digest()
    # the clinician's camera is up while the mimic sentence plays, not during the sgen one
    t_mimic, t_sgen = (T0 + 2.5) - (T0 - 0.3), (T0 + 4.8) - (T0 - 0.3)
    cam_box = (slice(6, 60), slice(190, 300))
    assert _frame(a, t_mimic)[cam_box].mean() < _frame(a, t_sgen)[cam_box].mean() - 40  # the dark clip vs the wall


@pytest.mark.slow
def test_the_sound_track_is_the_speech(recording, tmp_path):
    out = tmp_path / "f.mp4"
    info = film(read_script(recording), out, width=160, height=90, workers=1)
    pcm = np.frombuffer(
        subprocess.run(
            ["ffmpeg", "-v", "error", "-i", str(out), "-f", "s16le", "-ac", "1", "-ar", "16000", "-"],
            capture_output=True,
            check=True,
        ).stdout,
        np.int16,
    )
    assert abs(len(pcm) / RATE - info["duration_s"]) < 0.1
    env = np.abs(pcm.astype(float))
    at = lambda t: env[int((t + 0.3) * RATE) : int((t + 0.4) * RATE)].mean()  # noqa: E731  film starts 0.3 s early
    assert at(2.4) > 2 * at(0.6) > 1000  # the robot's speech (full) over the clinician's (quieter)
    assert at(0.2) < 50  # silence before anyone speaks


def test_a_film_that_cannot_be_written_is_one_line(tmp_path):
    from services.motion.render import Encoder, RenderError

    (tmp_path / "x.mp4").mkdir()  # ffmpeg cannot write a file where a folder is
    with pytest.raises(RenderError) as e:
        with Encoder(tmp_path / "x.mp4", 32, 32, 25) as enc:
            for _ in range(3):
                enc.write(np.zeros((32, 32, 3), np.uint8))
    assert "ffmpeg" in str(e.value) and "\n" not in str(e.value)
    with pytest.raises(RenderError), Encoder(tmp_path / "y.mp4", 32, 32, 25) as enc:
        enc.write(np.zeros((16, 16, 3), np.uint8))  # the wrong size
