"""ASR benchmark: real-time factor, streaming latency, word error rate, sentence count.

    python benchmarks/asr_bench.py [--model tiny.en|base|DIR] [--out asr_bench.json] [--no-stream]

1. Offline (the streaming core fed a file as fast as it goes, `medgest asr transcribe`):
   RTF = wall / audio seconds, WER against the reference, number of sentences, for
   ../shared/data/audio/jfk.flac and for clinician sentences of our own spoken by
   espeak-ng (0.8 s apart), with the Silero and the energy VAD.
2. Streaming: the asr node on a real zenoh bus (two peers on loopback) while the audio
   bridge publishes the espeak sentences in real time (100 ms chunks); for each sentence
   latency = the Utterance's publish stamp - the end of its speech (the last sample
   above -40 dBFS in the sentence's placed span), plus the same against the message's t1.
   Run with speculation on and off.
Targets (issue 3, 2-core machine): tiny.en RTF <= 0.2; published <= 0.5 s after the
sentence ends; WER <= 10 % on jfk; five spoken sentences -> five sentences.
"""
from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from common.paths import shared_data
from services.asr.audio import load_file  # noqa: E402
from services.asr.config import Settings  # noqa: E402
from services.asr.metrics import wer  # noqa: E402

RATE = 16000
JFK = shared_data("audio", "jfk.flac")
#: our own clinician-style sentences (none from the shared transcripts), shared with tests/asr
CLINIC = tuple(ln for ln in (ROOT / "tests" / "asr" / "clinic_sentences.txt").read_text().splitlines()
               if ln.strip() and not ln.startswith("#"))


def jfk_reference() -> str:
    for line in (JFK.parent / "transcripts.tsv").read_text().splitlines()[1:]:
        name, text, *_ = line.split("\t")
        if name == JFK.name:
            return text
    raise LookupError("no jfk transcript")


def make_clinic(d: Path, gap_s: float = 0.8) -> tuple[Path, list[tuple[float, float]]]:
    """Speak CLINIC with espeak-ng; returns the wav and each sentence's speech span."""
    import soundfile as sf

    gap = np.zeros(int(gap_s * RATE), np.float32)
    parts, spans, t = [gap], [], gap.size
    for i, s in enumerate(CLINIC):
        f = d / f"s{i}.wav"
        subprocess.run(["espeak-ng", "-v", "en-us", "-s", "150", "-w", str(f), s], check=True, capture_output=True)
        x = load_file(f)
        loud = np.nonzero(np.abs(x) > 0.01)[0]  # -40 dBFS: where the voice really is
        spans.append(((t + loud[0]) / RATE, (t + loud[-1] + 1) / RATE))
        parts += [x, gap]
        t += x.size + gap.size
    path = d / "clinic.wav"
    sf.write(path, np.concatenate(parts), RATE, subtype="PCM_16")
    return path, spans


def offline(path: Path, settings: Settings, reference: str, transcriber) -> dict:
    from services.asr.offline import transcribe_file

    r = transcribe_file(path, settings, transcriber=transcriber)
    text = " ".join(s["text"] for s in r["sentences"])
    return {"rtf": r["rtf"], "wall_s": r["wall_s"], "duration_s": r["duration_s"], "wer": round(wer(reference, text), 4),
            "sentences": len(r["sentences"]), "segments": r["segments"], "text": [s["text"] for s in r["sentences"]]}


def streaming(path: Path, spans: list[tuple[float, float]], settings: Settings, chunk_ms: int = 100) -> dict:
    import socket

    from common import keys
    from common.bus import Bus, TransportConfig
    from common.messages import Utterance
    from services.asr.bridge import publish_file
    from services.asr.node import run

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    ep = f"tcp/127.0.0.1:{port}"
    got: list[tuple[float, Utterance]] = []
    lock = threading.Lock()

    def on_utt(u: Utterance) -> None:
        with lock:
            got.append((time.time(), u))

    stop = threading.Event()
    with Bus(TransportConfig(listen=[ep]), "asr") as a, Bus(TransportConfig(connect=[ep]), "bench") as b:
        worker = threading.Thread(target=run, args=(settings, a, stop), daemon=True)
        worker.start()
        b.subscribe(keys.UTTERANCE, Utterance, on_utt)
        start = time.time() + 1.0
        publish_file(b, path, "pepper1", start_at=start, realtime=True, chunk_ms=chunk_ms, tail_silence_s=1.0, wait_s=30)
        deadline = time.time() + 5
        while time.time() < deadline and len(got) < len(spans):
            time.sleep(0.05)
        stop.set()
        worker.join(timeout=10)
    rows = []
    for recv, u in got:
        mid = (u.t0 + u.t1) / 2 - start
        k = min(range(len(spans)), key=lambda i: abs((spans[i][0] + spans[i][1]) / 2 - mid))
        speech_end = start + spans[k][1]
        rows.append({"text": u.text, "sentence": k, "published_after_speech_end_s": round(u.stamp - speech_end, 3),
                     "received_after_speech_end_s": round(recv - speech_end, 3),
                     "published_after_t1_s": round(u.stamp - u.t1, 3)})
    lat = np.array([r["published_after_speech_end_s"] for r in rows]) if rows else np.zeros(1)
    return {"speculate": settings.speculate, "utterances": len(got), "expected": len(spans),
            "latency_mean_s": round(float(lat.mean()), 3), "latency_p50_s": round(float(np.median(lat)), 3),
            "latency_max_s": round(float(lat.max()), 3), "rows": rows}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="tiny.en")
    ap.add_argument("--models-dir", default=None)
    ap.add_argument("--out", default="asr_bench.json")
    ap.add_argument("--no-stream", action="store_true", help="skip the real-time streaming runs")
    ap.add_argument("--stream-only", action="store_true", help="only the streaming runs")
    ap.add_argument("--chunk-ms", type=int, default=100, help="audio chunk length the bridge publishes")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="FIELD=VALUE",
                    help="an asr setting for every run (as `medgest asr run --set`)")
    args = ap.parse_args()
    import logging

    logging.basicConfig(level=logging.WARNING)
    from common.settings import load_settings
    from services.asr.transcriber import WhisperTranscriber

    base = load_settings(Settings, "asr", None, [f"model={json.dumps(args.model)}", *args.overrides], env={})
    if args.models_dir:
        base = base.model_copy(update={"models_dir": args.models_dir})
    t = time.perf_counter()
    tr = WhisperTranscriber(**base.transcriber_kwargs())
    load_s = time.perf_counter() - t
    tr.warm_up()
    result: dict = {"model": tr.model_name, "load_s": round(load_s, 3), "machine": platform.machine(),
                    "cpus": __import__("os").cpu_count(), "load_avg": __import__("os").getloadavg()[0],
                    "settings": base.model_dump(), "offline": {}, "streaming": []}
    with tempfile.TemporaryDirectory() as d:
        clinic, spans = make_clinic(Path(d))
        refs = {"jfk": (JFK, jfk_reference()), "clinic": (clinic, " ".join(CLINIC))}
        for vad in (() if args.stream_only else ("silero", "energy")):
            s = base.model_copy(update={"vad": vad})
            for name, (path, ref) in refs.items():
                r = offline(path, s, ref, tr)
                result["offline"][f"{name}/{vad}"] = r
                print(f"offline {name:6s} vad={vad:6s} rtf={r['rtf']:.3f} wer={r['wer']:.3f} "
                      f"sentences={r['sentences']} (of {len(CLINIC) if name == 'clinic' else 1})")
        if not args.no_stream:
            for spec in (True, False):
                r = streaming(clinic, spans, base.model_copy(update={"speculate": spec}), args.chunk_ms)
                result["streaming"].append(r)
                print(f"stream speculate={spec!s:5s} utterances={r['utterances']}/{r['expected']} latency "
                      f"mean={r['latency_mean_s']:.3f}s p50={r['latency_p50_s']:.3f}s max={r['latency_max_s']:.3f}s")
    Path(args.out).write_text(json.dumps(result, indent=2) + "\n")
    print(f"-> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
