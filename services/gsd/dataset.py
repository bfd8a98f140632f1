"""The paper's dataset pipeline, for users with their own consultation recordings:

1. ``build``: transcribe every video (or audio file) in a folder with the asr service's
   offline path (faster-whisper + its sentence reconstruction), cut each sentence's clip
   with FFmpeg, label every sentence with several labellers (any backends, e.g.
   ``embedded``, ``ollama:qwen3:8b``, ``ollama:gemma3:4b``), write
   ``sentences.tsv`` and ``disagreements.tsv`` (the sentences the labellers do not agree
   on, with an empty ``human`` column for a person to fill in).
2. ``resolve``: read the filled-in file back, take the unanimous label or the human's,
   write ``dataset.tsv`` (``text<TAB>label``, ready for ``medgest gsd train --add``) and
   ``report.json``: the inter-model disagreement rate, pairwise agreement, and each
   model's agreement with the human on the disputed sentences and with the final labels.
"""

from __future__ import annotations

import csv
import json
import logging
import subprocess
from collections.abc import Callable
from itertools import combinations
from pathlib import Path

from services.gsd.backend import LABELS, Backend

log = logging.getLogger(__name__)

VIDEO_EXT = {".mp4", ".mov", ".mkv", ".webm", ".avi", ".m4v"}
AUDIO_EXT = {".wav", ".flac", ".mp3", ".ogg", ".m4a"}
SENT_COLS = ("id", "file", "t0", "t1", "clip", "text")


class DatasetError(ValueError):
    """Bad folder, labeller or resolved file; one line."""


def find_media(folder: str | Path) -> list[Path]:
    folder = Path(folder)
    if not folder.is_dir():
        raise DatasetError(f"{folder} is not a folder")
    files = sorted(p for p in folder.iterdir() if p.suffix.lower() in VIDEO_EXT | AUDIO_EXT)
    if not files:
        raise DatasetError(f"{folder} holds no video or audio ({', '.join(sorted(VIDEO_EXT | AUDIO_EXT))})")
    return files


def make_labellers(specs: list[str], settings) -> dict[str, Backend]:
    """``name`` or ``ollama:MODEL`` -> backend; at least two, all distinct."""
    from services.gsd.factory import make_backend

    if len(specs) < 2 or len(set(specs)) != len(specs):
        raise DatasetError(f"need at least two different labellers, got {specs}")
    out = {}
    for spec in specs:
        name, _, model = spec.partition(":")
        s = settings.model_copy(update={"ollama_model": model}) if model else settings
        try:
            out[spec] = make_backend(name, s)
        except ValueError as exc:
            raise DatasetError(str(exc)) from None
    return out


def cut_clip(src: Path, t0: float, t1: float, dst: Path) -> None:
    """The [t0, t1] span of ``src`` into ``dst`` (re-encoded, so cuts are exact)."""
    import imageio_ffmpeg

    video = src.suffix.lower() in VIDEO_EXT
    cmd = [
        imageio_ffmpeg.get_ffmpeg_exe(),
        "-y",
        "-loglevel",
        "error",
        "-ss",
        f"{t0:.3f}",
        "-i",
        str(src),
        "-t",
        f"{max(t1 - t0, 0.05):.3f}",
    ]
    cmd += ["-c:v", "libx264", "-preset", "ultrafast", "-c:a", "aac"] if video else ["-vn"]
    cmd.append(str(dst))
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise DatasetError(f"ffmpeg cannot cut {src.name} [{t0:.2f}, {t1:.2f}]: {r.stderr.strip()[:200]}")


def build(
    folder: str | Path,
    out: str | Path,
    labellers: dict[str, Backend],
    transcribe: Callable[[Path], list[dict]],
    clips: bool = True,
    progress: bool = True,
) -> dict:
    """Stage 1; returns the disagreement summary (also in ``out/build.json``)."""
    from tqdm import tqdm

    out = Path(out)
    (out / "clips").mkdir(parents=True, exist_ok=True)
    rows = []
    for media in find_media(folder):
        sentences = transcribe(media)
        log.info("%s: %d sentences", media.name, len(sentences))
        for i, s in enumerate(tqdm(sentences, desc=media.name, disable=not progress, unit="sent")):
            sid = f"{media.stem}-{i:04d}"
            clip = ""
            if clips:
                dst = out / "clips" / f"{sid}{'.mp4' if media.suffix.lower() in VIDEO_EXT else '.wav'}"
                cut_clip(media, float(s["t0"]), float(s["t1"]), dst)
                clip = str(dst.relative_to(out))
            row = {
                "id": sid,
                "file": media.name,
                "t0": f"{s['t0']:.3f}",
                "t1": f"{s['t1']:.3f}",
                "clip": clip,
                "text": " ".join(s["text"].split()),
            }
            for name, b in labellers.items():
                row[name] = b.classify(row["text"]).label
            rows.append(row)
    names = list(labellers)
    _write(out / "sentences.tsv", [*SENT_COLS, *names], rows)
    disputed = [r for r in rows if len({r[n] for n in names}) > 1]
    _write(out / "disagreements.tsv", ["id", "text", *names, "human"], [{**r, "human": ""} for r in disputed])
    summary = {
        "sentences": len(rows),
        "disputed": len(disputed),
        "labellers": names,
        "disagreement_rate": len(disputed) / len(rows) if rows else 0.0,
        "pairwise_agreement": _pairwise(rows, names),
    }
    (out / "build.json").write_text(json.dumps(summary, indent=2))
    return summary


def resolve(out: str | Path) -> dict:
    """Stage 2: read the human's labels back; write dataset.tsv and report.json."""
    out = Path(out)
    rows = _read(out / "sentences.tsv")
    names = [c for c in rows[0] if c not in SENT_COLS] if rows else []
    disputed = {r["id"]: r for r in _read(out / "disagreements.tsv")}
    human: dict[str, str] = {}
    missing = []
    for sid, r in disputed.items():
        lab = (r.get("human") or "").strip().upper()
        if not lab:
            missing.append(sid)
        elif lab not in LABELS:
            raise DatasetError(
                f"disagreements.tsv, {sid}: human label {r['human']!r} is not one of {', '.join(LABELS)}"
            )
        human[sid] = lab
    if missing:
        raise DatasetError(f"disagreements.tsv: {len(missing)} sentence(s) still need a human label, e.g. {missing[0]}")
    final = {}
    for r in rows:
        if r["id"] in human:
            final[r["id"]] = human[r["id"]]
        else:
            votes = {r[n] for n in names}
            if len(votes) != 1:
                raise DatasetError(f"sentence {r['id']} is disputed but missing from disagreements.tsv")
            final[r["id"]] = votes.pop()
    with (out / "dataset.tsv").open("w", encoding="utf-8") as f:
        f.write("text\tlabel\n")
        for r in rows:
            f.write(f"{r['text']}\t{final[r['id']]}\n")
    n = len(rows)
    report = {
        "sentences": n,
        "disputed": len(human),
        "labellers": names,
        "disagreement_rate": len(human) / n if n else 0.0,
        "pairwise_agreement": _pairwise(rows, names),
        "agreement_with_human_on_disputed": {
            m: (sum(disputed[s][m] == human[s] for s in human) / len(human) if human else None) for m in names
        },
        "agreement_with_final_labels": {
            m: (sum(r[m] == final[r["id"]] for r in rows) / n if n else None) for m in names
        },
        "final_counts": {lab: sum(v == lab for v in final.values()) for lab in LABELS},
    }
    (out / "report.json").write_text(json.dumps(report, indent=2))
    return report


def _pairwise(rows: list[dict], names: list[str]) -> dict[str, float]:
    if not rows:
        return {}
    return {f"{a}~{b}": sum(r[a] == r[b] for r in rows) / len(rows) for a, b in combinations(names, 2)}


def _write(path: Path, cols: list[str], rows: list[dict]) -> None:
    with path.open("w", encoding="utf-8", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, delimiter="\t", extrasaction="ignore", quoting=csv.QUOTE_MINIMAL)
        w.writeheader()
        w.writerows(rows)


def _read(path: Path) -> list[dict]:
    try:
        with path.open(encoding="utf-8", newline="") as f:
            return list(csv.DictReader(f, delimiter="\t"))
    except FileNotFoundError:
        raise DatasetError(f"{path} does not exist (run medgest dataset build first)") from None
