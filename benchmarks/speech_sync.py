"""Speech with the gesture, in the simulator: how far apart the robot's speech and its
gesture start, and how well the gesture's length fits the speech.

    python -m benchmarks.speech_sync [--sentences 30] [--source espeak] [--out speech_sync.json]

The arbiter's Controller drives the PyBullet Pepper at 50 Hz (planning on its worker
thread, as the service does) with a SimSpeaker: espeak-ng renders each sentence (the
clinician sentences of tests/asr/clinic_sentences.txt, cycled), and sgen's embedded
generator makes each gesture from that speech; for every other sentence the gesture
is instead a mimic-like 4 s sweep, so the fit has to compress it. Sentences arrive one
every 3.5 s (about as fast as they are said, so gestures sometimes queue). Per
executed sentence: the Outcome's speech_offset_ms (speech start - first trajectory frame
reached), and the planned gesture length against the speech length.
Target (issue 23): |offset| p95 <= 100 ms.
"""

from __future__ import annotations

import argparse
import os
import sys
import threading
import time
from pathlib import Path

import numpy as np

from benchmarks._report import emit
from common.joints import REST_POSE
from common.messages import Label, SpeechAct, Trajectory, Utterance
from services.motion.backends.sim import PyBulletBackend
from services.motion.config import Settings
from services.motion.controller import Controller
from services.motion.engine import Engine
from services.motion.planner import Planner
from services.motion.speech import SimSpeaker, SpeechSync
from services.sgen.embedded import generate

SENTENCES = Path(__file__).resolve().parent.parent / "tests" / "asr" / "clinic_sentences.txt"


def sweep(duration: float = 4.0, n: int = 33) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0, duration, n)
    a = np.tile(REST_POSE, (n, 1))
    s = np.sin(np.pi * t / duration)
    a[:, 6] -= 1.1 * s
    a[:, 7] -= 0.4 * s
    a[:, 0] += 0.3 * s
    return t, a


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sentences", type=int, default=30)
    ap.add_argument("--source", choices=["espeak", "utterance"], default="espeak")
    ap.add_argument("--gap", type=float, default=3.5, help="seconds between sentences arriving")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    texts = [ln.strip() for ln in SENTENCES.read_text().splitlines() if ln.strip()]
    settings = Settings(speech=args.source)
    engine = Engine(settings.engine_config("pepper1"), active=True, planner=Planner(threaded=True))
    speaker = SimSpeaker(args.source)
    sync = SpeechSync(speaker, engine.cfg.safety)
    outcomes = []
    lock = threading.Lock()

    def sink(out) -> None:
        with lock:
            outcomes.extend(out.outcomes)

    ctl = Controller(engine, PyBulletBackend(), sink, speech=sync)
    stop = threading.Event()
    threads = ctl.start(stop)
    fits = []
    try:
        for i in range(args.sentences):
            uid, text = f"s{i:03d}", texts[i % len(texts)]
            audio, rate = speaker._synth(text)  # the sentence as the microphone heard it (same voice)
            now = time.time()
            u = Utterance(
                robot="pepper1",
                utterance_id=uid,
                seq=i,
                text=text,
                t0=now - len(audio) / rate,
                t1=now,
                confidence=0.9,
                sample_rate=rate,
                audio=audio,
            )
            ctl.on_utterance(u)
            mimic = i % 2 == 1
            if mimic:
                t, a = sweep()
            else:
                g = generate(audio, rate, text, seed=i)
                t, a = g.times, g.angles
            lab = Label(
                robot="pepper1",
                utterance_id=uid,
                label=SpeechAct.INSTRUCTION if mimic else SpeechAct.NEITHER,
                confidence=0.9,
                backend="bench",
                latency_ms=1.0,
                t0=u.t0,
                t1=u.t1,
                utterance_stamp=now,
            )
            ctl.on_label(lab)
            tr = Trajectory(robot="pepper1", utterance_id=uid, source="mimic" if mimic else "sgen", times=t, angles=a)
            fitted = sync.fit(tr)
            fits.append(fitted.info.get("speech_fit", {}))
            with ctl.lock:
                engine.on_trajectory(fitted, ctl.clock())
            stop.wait(args.gap)
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            with lock:
                if len(outcomes) >= args.sentences:
                    break
            stop.wait(0.2)
    finally:
        stop.set()
        for th in threads:
            th.join(timeout=5)
    done = [o for o in outcomes if o.status == "executed"]
    off = np.array([o.speech_offset_ms for o in done if o.speech_offset_ms is not None])
    spoke = [f for f in fits if f]
    ratio = np.array([f["planned_s"] / f["speech_s"] for f in spoke])
    results = {
        "sentences": args.sentences,
        "source": args.source,
        "executed": len(done),
        "dropped": [f"{o.utterance_id}: {o.reason}" for o in outcomes if o.status != "executed"],
        "with_speech": int(len(off)),
        "abs_offset_ms": {
            "p50": round(float(np.percentile(np.abs(off), 50)), 1) if len(off) else None,
            "p95": round(float(np.percentile(np.abs(off), 95)), 1) if len(off) else None,
            "max": round(float(np.max(np.abs(off))), 1) if len(off) else None,
        },
        "gesture_over_speech_length": {
            "median": round(float(np.median(ratio)), 3) if len(ratio) else None,
            "max": round(float(np.max(ratio)), 3) if len(ratio) else None,
            "limited_by_the_safety_stage": int(sum(bool(f["limited"]) for f in spoke)),
        },
        "load": [round(x, 2) for x in os.getloadavg()],
        "target": "|offset| p95 <= 100 ms",
    }
    return emit(results, args.out)


if __name__ == "__main__":
    sys.exit(main())
