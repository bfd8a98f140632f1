"""ASR benchmark: real-time factor, streaming latency, word error rate, sentence count.

    python -m benchmarks.asr_bench [--model tiny.en|base|DIR] [--out asr_bench.json]
                                   [--no-stream | --stream-only] [--runs 3] [--set FIELD=VALUE]

1. Offline (the streaming core fed a file as fast as it goes, `medgest asr transcribe`,
   so Whisper's full 30 s window unless --set window_s=...): RTF = wall / audio
   seconds, WER against the reference, number of sentences, for
   ../shared/data/audio/jfk.flac and for clinician sentences of our own spoken by
   espeak-ng (0.8 s apart), with the Silero and the energy VAD.
2. Streaming: the asr node (service settings) on a real zenoh bus (two peers on
   loopback) while the audio bridge publishes, in real time in 100 ms chunks, the
   espeak sentences followed by jfk.flac. For each utterance, latency = its publish
   stamp - the end of its speech (the end of the last 10 ms frame above -35 dBFS
   between its t0 and t1 + 0.3 s); mean / p50 / p95 / max over all utterances of
   ``--runs`` runs, also per source (clinic, jfk) and split into sentences (terminal
   punctuation: published when the silence confirms) and held pieces (no terminal
   punctuation: published when ``hold_s`` runs out, so ~hold_s late by design); then
   one run without speculation.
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
from typing import Any

import numpy as np

from common.paths import shared_data
from services.asr.audio import load_file
from services.asr.config import Settings
from services.asr.metrics import wer
from services.asr.sentences import ends_sentence

ROOT = Path(__file__).resolve().parents[1]


RATE = 16000
JFK = shared_data("audio", "jfk.flac")
#: the speaker's last word ends here; from 10.7 s the crowd gets louder than -35 dBFS
#: (read off the 10 ms frame levels of the file)
JFK_SPEECH_END_S = 10.45
#: our own clinician-style sentences (none from the shared transcripts), shared with tests/asr
CLINIC = tuple(
    ln
    for ln in (ROOT / "tests" / "asr" / "clinic_sentences.txt").read_text().splitlines()
    if ln.strip() and not ln.startswith("#")
)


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
    return {
        "rtf": r["rtf"],
        "wall_s": r["wall_s"],
        "duration_s": r["duration_s"],
        "wer": round(wer(reference, text), 4),
        "sentences": len(r["sentences"]),
        "segments": r["segments"],
        "text": [s["text"] for s in r["sentences"]],
    }


def voiced_frames(x: np.ndarray, db: float = -35.0, min_run: int = 3) -> np.ndarray:
    """True for each 10 ms frame of ``x`` whose RMS is above ``db`` dBFS, in runs of at
    least ``min_run`` frames (a click is not speech)."""
    f = x[: len(x) // 160 * 160].reshape(-1, 160).astype(np.float64)
    loud = 20 * np.log10(np.sqrt((f**2).mean(axis=1)) + 1e-9) > db
    out = np.zeros_like(loud)
    i = 0
    while i < len(loud):
        if loud[i]:
            j = i
            while j < len(loud) and loud[j]:
                j += 1
            if j - i >= min_run:
                out[i:j] = True
            i = j
        else:
            i += 1
    return out


def make_stream(d: Path, clinic: Path, gap_s: float = 0.8) -> tuple[Path, float, np.ndarray]:
    """clinic sentences, a gap, then jfk.flac: the wav, where jfk starts (s), voiced frames."""
    import soundfile as sf

    a, b = load_file(clinic), load_file(JFK)
    x = np.concatenate([a, np.zeros(int(gap_s * RATE), np.float32), b])
    path = d / "stream.wav"
    sf.write(path, x, RATE, subtype="PCM_16")
    jfk_at = (len(a) + int(gap_s * RATE)) / RATE
    voiced = voiced_frames(x)
    voiced[int((jfk_at + JFK_SPEECH_END_S) * 100) :] = False  # the crowd, not the speaker
    return path, jfk_at, voiced


def summary(values: list[float]) -> dict:
    v = np.asarray(values, np.float64)
    if v.size == 0:
        return {"n": 0}
    return {
        "n": int(v.size),
        "mean": round(float(v.mean()), 3),
        "p50": round(float(np.median(v)), 3),
        "p95": round(float(np.percentile(v, 95)), 3),
        "max": round(float(v.max()), 3),
    }


def streaming(path: Path, jfk_at: float, voiced: np.ndarray, settings: Settings, chunk_ms: int = 100) -> dict:
    import socket

    from apps.bridges.audio import publish_file
    from common import keys
    from common.bus import Bus, TransportConfig
    from common.messages import Utterance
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
        r = publish_file(
            b, path, "pepper1", start_at=start, realtime=True, chunk_ms=chunk_ms, tail_silence_s=1.0, wait_s=30
        )
        deadline = time.time() + 3
        while time.time() < deadline:  # the last sentence, or an idle flush
            time.sleep(0.05)
        stop.set()
        worker.join(timeout=10)
    rows: list[dict[str, Any]] = []
    us = sorted((u for _, u in got), key=lambda u: u.t0)
    recv = {u.utterance_id: t for t, u in got}
    for i, u in enumerate(us):
        lo = max(0, int((u.t0 - start) * 100))
        hi = int((u.t1 + 0.3 - start) * 100)
        if i + 1 < len(us):
            hi = min(hi, int((us[i + 1].t0 - start) * 100))
        idx = np.nonzero(voiced[lo : max(hi, lo + 1)])[0]
        speech_end = start + ((lo + idx[-1] + 1) / 100 if idx.size else u.t1 - start)
        rows.append(
            {
                "text": u.text,
                "source": "jfk" if u.t0 - start >= jfk_at - 0.3 else "clinic",
                "sentence": ends_sentence(u.text.split()[-1]),
                "published_after_speech_end_s": round(u.stamp - speech_end, 3),
                "received_after_speech_end_s": round(recv[u.utterance_id] - speech_end, 3),
                "published_after_t1_s": round(u.stamp - u.t1, 3),
            }
        )
    lat = [r["published_after_speech_end_s"] for r in rows]
    return {
        "speculate": settings.speculate,
        "utterances": len(got),
        "clinic_utterances": sum(r["source"] == "clinic" for r in rows),
        "jfk_utterances": sum(r["source"] == "jfk" for r in rows),
        "audio_s": r["duration_s"],
        "latency": summary(lat),
        "rows": rows,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="tiny.en")
    ap.add_argument("--models-dir", default=None)
    ap.add_argument("--out", default="asr_bench.json")
    ap.add_argument("--no-stream", action="store_true", help="skip the real-time streaming runs")
    ap.add_argument("--stream-only", action="store_true", help="only the streaming runs")
    ap.add_argument("--chunk-ms", type=int, default=100, help="audio chunk length the bridge publishes")
    ap.add_argument("--runs", type=int, default=3, help="streaming runs with the service settings (pooled)")
    ap.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="an asr setting for every run (as `medgest asr run --set`)",
    )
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
    result: dict = {
        "model": tr.model_name,
        "load_s": round(load_s, 3),
        "machine": platform.machine(),
        "cpus": __import__("os").cpu_count(),
        "load_avg": __import__("os").getloadavg()[0],
        "settings": base.model_dump(),
        "offline": {},
        "streaming": [],
    }
    with tempfile.TemporaryDirectory() as d:
        clinic, _spans = make_clinic(Path(d))
        refs = {"jfk": (JFK, jfk_reference()), "clinic": (clinic, " ".join(CLINIC))}
        if not args.stream_only:
            from services.asr.offline import OFFLINE_WINDOW_S

            window = base.window_s if "window_s" in base.model_fields_set else OFFLINE_WINDOW_S
            off_tr = WhisperTranscriber(**{**base.transcriber_kwargs(), "window_s": window})
            off_tr.warm_up()
            result["offline_window_s"] = window
            # `medgest asr transcribe` with both VADs, then the service's own (short) window
            runs = [("silero", off_tr, ""), ("energy", off_tr, "")]
            if base.window_s != window:
                runs.append(("silero", tr, f"@{base.window_s:g}s"))
            for vad, transcriber, tag in runs:
                s = base.model_copy(update={"vad": vad})
                w = transcriber.window_s or 30
                for name, (path, ref) in refs.items():
                    r = offline(path, s, ref, transcriber)
                    result["offline"][f"{name}/{vad}{tag}"] = r
                    print(
                        f"offline {name:6s} vad={vad:6s} window={w:g}s rtf={r['rtf']:.3f} "
                        f"wer={r['wer']:.3f} sentences={r['sentences']} "
                        f"(of {len(CLINIC) if name == 'clinic' else 1})"
                    )
        if not args.no_stream:
            path, jfk_at, voiced = make_stream(Path(d), clinic)
            configs = [("service", base)] * args.runs + [
                ("no speculation", base.model_copy(update={"speculate": False}))
            ]
            pooled: dict[str, list[float]] = {}
            for label, s in configs:
                r = streaming(path, jfk_at, voiced, s, args.chunk_ms)
                r["config"] = label
                result["streaming"].append(r)
                lat = r["latency"]
                print(
                    f"stream {label:14s} utterances={r['utterances']} (clinic {r['clinic_utterances']}/"
                    f"{len(CLINIC)}, jfk {r['jfk_utterances']}) latency mean={lat['mean']:.3f}s "
                    f"p50={lat['p50']:.3f}s p95={lat['p95']:.3f}s max={lat['max']:.3f}s"
                )
                if label == "service":
                    for row in r["rows"]:
                        keys = ("all", row["source"], "sentences" if row["sentence"] else "held pieces")
                        for key in keys:
                            pooled.setdefault(key, []).append(row["published_after_speech_end_s"])
            result["streaming_summary"] = {k: summary(v) for k, v in pooled.items()}
            for k, v in result["streaming_summary"].items():
                print(
                    f"stream service, {args.runs} runs, {k:11s}: n={v['n']} mean={v['mean']:.3f}s "
                    f"p50={v['p50']:.3f}s p95={v['p95']:.3f}s max={v['max']:.3f}s"
                )
    result["load_avg_end"] = __import__("os").getloadavg()[0]
    print(f"load average {result['load_avg']:.2f} at the start, {result['load_avg_end']:.2f} at the end")
    Path(args.out).write_text(json.dumps(result, indent=2) + "\n")
    print(f"-> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
