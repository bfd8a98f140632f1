"""``medgest dataset build|resolve``: the paper's dataset pipeline for your own consultation
videos, ASR (services/asr) then several gsd labellers (services/gsd/dataset.py). An app,
because it combines two services; heavy imports inside."""

from __future__ import annotations

import argparse
import json
import sys

from common.cliargs import UsageError, add_set_arg


def register(sub: argparse._SubParsersAction) -> None:
    d = sub.add_parser("dataset", help="the paper's dataset pipeline for your own consultation videos")
    steps = d.add_subparsers(dest="step", metavar="STEP")
    steps.required = True
    b = steps.add_parser("build", help="transcribe, rebuild sentences, cut clips, label with several models")
    b.add_argument("--videos", required=True, help="folder of videos (or audio files)")
    b.add_argument("--out", required=True, help="output folder")
    b.add_argument(
        "--labellers",
        default="embedded,ollama:qwen3:8b",
        help="comma-separated backends, ollama:MODEL for an Ollama model (default embedded,ollama:qwen3:8b)",
    )
    b.add_argument("--asr-model", default="tiny.en", help="Whisper model for transcription (default tiny.en)")
    b.add_argument("--no-clips", action="store_true", help="do not cut a clip per sentence")
    add_set_arg(b, "a gsd setting for the labellers, e.g. ollama_host=http://gpu-pc:11434 (repeatable)")
    b.set_defaults(func=_build)
    r = steps.add_parser("resolve", help="read the human-resolved disagreements.tsv; write dataset.tsv + report.json")
    r.add_argument("--dir", required=True, help="the folder build wrote")
    r.set_defaults(func=_resolve)


def _build(args: argparse.Namespace) -> int:
    from pathlib import Path

    from common.settings import SettingsError, load_settings
    from services.asr.audio import AudioFileError
    from services.asr.config import Settings as AsrSettings
    from services.asr.models import ModelError
    from services.asr.offline import transcribe_file
    from services.gsd.backend import BackendError
    from services.gsd.config import Settings
    from services.gsd.dataset import DatasetError, build, find_media, make_labellers

    try:
        find_media(args.videos)
        settings = load_settings(Settings, "gsd", None, args.overrides)
        labellers = make_labellers([s.strip() for s in args.labellers.split(",") if s.strip()], settings)
        asr = AsrSettings(model=args.asr_model)
    except (DatasetError, SettingsError, ValueError) as exc:  # ModelError is a ValueError
        raise UsageError(str(exc)) from None

    def transcribe(path: Path) -> list[dict]:
        return transcribe_file(path, asr)["sentences"]

    try:
        summary = build(
            args.videos, args.out, labellers, transcribe, clips=not args.no_clips, progress=sys.stderr.isatty()
        )
    except (DatasetError, AudioFileError, ModelError) as exc:
        raise UsageError(str(exc)) from None
    except BackendError as exc:
        print(f"medgest dataset: {exc}", file=sys.stderr)
        return 1
    print(json.dumps(summary))
    return 0


def _resolve(args: argparse.Namespace) -> int:
    from services.gsd.dataset import DatasetError, resolve

    try:
        report = resolve(args.dir)
    except DatasetError as exc:
        raise UsageError(str(exc)) from None
    print(json.dumps(report))
    return 0
