"""Spoken, not only written: the gesture path of frozen-test sentences after ASR.

    python -m benchmarks.gsd_spoken [--models tiny.en,base] [--per-class 40] [--out gsd_spoken.json]

Draws ``--per-class`` sentences of each label from the frozen test conversations (the
first by a hash of their id, so the draw is fixed), speaks each with espeak-ng, runs the
asr service's offline path (Silero VAD, sentence rebuilding) with each Whisper model,
joins what it heard and labels that with the embedded classifier. Reports, per model, how
often the robot would take the right path (mimic for CONSENT or INSTRUCTION, co-speech
for NEITHER) against the labels, and against the path the written sentence gets, with the
word error rate and the ASR real-time factor. Needs espeak-ng (deploy/setup.sh installs
it) and, for base, ``medgest asr setup-models``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def mimics(label: str) -> bool:
    return label in ("CONSENT", "INSTRUCTION")


def draw(per_class: int):
    from services.gsd import corpus

    _, frozen = corpus.frozen_split(corpus.transcript_examples())
    out = []
    for label in ("CONSENT", "INSTRUCTION", "NEITHER"):
        pool = sorted(
            (e for e in frozen if e.label == label), key=lambda e: hashlib.sha256(e.text.encode()).hexdigest()
        )
        out += pool[:per_class]
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default="tiny.en,base")
    ap.add_argument("--per-class", type=int, default=40, help="sentences of each label (CONSENT has fewer)")
    ap.add_argument("--out", default="gsd_spoken.json")
    args = ap.parse_args(argv)
    import soundfile as sf
    from tqdm import tqdm

    from apps.demo.consultation import ConsultationError, speak
    from services.asr.config import Settings as AsrSettings
    from services.asr.metrics import wer
    from services.asr.offline import transcribe_file
    from services.asr.transcriber import WhisperTranscriber
    from services.gsd.config import Settings
    from services.gsd.embedded import from_settings

    sentences = draw(args.per_class)
    gsd = from_settings(Settings())
    written = [gsd.classify(e.text).label for e in sentences]
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        wavs = []
        try:
            for i, e in enumerate(tqdm(sentences, desc="espeak-ng", unit="sent")):
                wavs.append(Path(tmp) / f"{i}.wav")
                sf.write(wavs[-1], speak(e.text), 16000)
        except ConsultationError as exc:
            print(f"gsd_spoken: {exc}", file=sys.stderr)
            return 2
        for model in args.models.split(","):
            settings = AsrSettings(model=model)
            tr = WhisperTranscriber(**settings.transcriber_kwargs())
            heard, errs, wall, audio = [], [], 0.0, 0.0
            for e, wav in zip(tqdm(sentences, desc=model, unit="sent"), wavs):
                t0 = time.perf_counter()
                r = transcribe_file(wav, settings, transcriber=tr)
                wall += time.perf_counter() - t0
                audio += r["duration_s"]
                text = " ".join(s["text"] for s in r["sentences"]).strip()
                heard.append(text)
                errs.append(wer(e.text, text))
            labels = [gsd.classify(t).label if t else "NEITHER" for t in heard]
            gold = [mimics(e.label) for e in sentences]
            path = [mimics(x) for x in labels]
            results[model] = {
                "n": len(sentences),
                "path_accuracy": float(np.mean([a == b for a, b in zip(path, gold)])),
                "path_accuracy_written": float(np.mean([mimics(w) == g for w, g in zip(written, gold)])),
                "path_agrees_with_written": float(np.mean([a == mimics(w) for a, w in zip(path, written)])),
                "wer_mean": float(np.mean(errs)),
                "rtf": wall / audio if audio else 0.0,
                # sentence texts stay out of the results file (the corpora's licences): counts only
                "path_changed_by_asr": sum(mimics(w) != mimics(x) for w, x in zip(written, labels)),
            }
    print("| Whisper | n | path accuracy (heard) | path accuracy (written) | heard = written path | WER | RTF |")
    print("|---|---|---|---|---|---|---|")
    for model, r in results.items():
        print(
            f"| {model} | {r['n']} | {r['path_accuracy']:.3f} | {r['path_accuracy_written']:.3f} | "
            f"{r['path_agrees_with_written']:.3f} | {r['wer_mean']:.3f} | {r['rtf']:.3f} |"
        )
    Path(args.out).write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
