"""The study's sentence file: TSV with a header naming its columns.

``id`` (required), ``text``, ``video``, ``video_start``. A row without text takes it
from the shared transcripts when its id is a reference ``<transcript file>:<sentence
id>`` (as apps/demo/demo_sentences.tsv); ``video`` is the clinician's camera clip for
the mimic condition (relative to the TSV's folder; default the shared
raise_arm_thumbs_up.mp4) and ``video_start`` where in it the sentence begins (s).
Each bad row is one line in ``errors`` naming it; the good rows are kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from apps.demo.consultation import clean

COLUMNS = ("id", "text", "video", "video_start")
DEFAULT_VIDEO = ("video", "raise_arm_thumbs_up.mp4")


@dataclass(frozen=True)
class Sentence:
    id: str
    text: str
    video: Path
    video_start: float = 0.0


class SentenceFileError(ValueError):
    """The file as a whole cannot be read (one line)."""


def _transcript(shared: Path, fname: str, cache: dict[str, dict[str, str] | None]) -> dict[str, str] | None:
    if fname not in cache:
        path = shared / "data" / "transcripts" / fname
        if "/" in fname or not path.is_file():
            cache[fname] = None
        else:
            rows = path.read_text(errors="replace").splitlines()
            cache[fname] = dict(r.split("\t", 1) for r in rows if "\t" in r)
    return cache[fname]


def load(path: Path, shared: Path) -> tuple[list[Sentence], list[str]]:
    """(sentences, errors): every row that can be used, and one line per row that cannot."""
    try:
        lines = path.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise SentenceFileError(f"cannot read {path}: {exc}") from None
    rows = [ln for ln in lines if ln.strip() and not ln.startswith("#")]
    if not rows:
        raise SentenceFileError(f"{path} is empty: it needs a header ({', '.join(COLUMNS)}) and rows")
    header = [h.strip() for h in rows[0].split("\t")]
    unknown = [h for h in header if h not in COLUMNS]
    if "id" not in header or unknown:
        raise SentenceFileError(
            f"{path}: header {header} must have an id column and only {', '.join(COLUMNS)} (unknown: {unknown})"
        )
    default_video = shared.joinpath("data", *DEFAULT_VIDEO)
    cache: dict[str, dict[str, str] | None] = {}
    seen: set[str] = set()
    out, errors = [], []
    for n, line in enumerate(rows[1:], start=2):
        cells = [c.strip() for c in line.split("\t")]
        row = dict(zip(header, cells + [""] * (len(header) - len(cells))))
        sid = row["id"]
        where = f"row {n} (id {sid!r})" if sid else f"row {n}"
        if len(cells) > len(header):
            errors.append(f"{where}: {len(cells)} cells for {len(header)} columns")
            continue
        if not sid:
            errors.append(f"{where}: empty id")
            continue
        if sid in seen:
            errors.append(f"{where}: duplicate id")
            continue
        text = clean(row.get("text", ""))
        if not text:
            if ":" not in sid:
                errors.append(f"{where}: empty text, and the id is no transcript reference (file:sentence)")
                continue
            fname, ref = sid.split(":", 1)
            table = _transcript(shared, fname, cache)
            if table is None:
                errors.append(f"{where}: unknown id: no transcript {fname} in {shared / 'data' / 'transcripts'}")
                continue
            if ref not in table:
                errors.append(f"{where}: unknown id: sentence {ref} is not in {fname}")
                continue
            text = clean(table[ref])
            if not text:
                errors.append(f"{where}: empty text in {fname}")
                continue
        video = Path(row["video"]) if row.get("video") else default_video
        if not video.is_absolute() and row.get("video"):
            video = path.parent / video
        if not video.is_file():
            errors.append(f"{where}: video {video} does not exist")
            continue
        try:
            start = float(row.get("video_start") or 0.0)
        except ValueError:
            errors.append(f"{where}: video_start {row['video_start']!r} is not a number")
            continue
        if not math.isfinite(start) or start < 0:
            errors.append(f"{where}: video_start must be >= 0 s")
            continue
        seen.add(sid)
        out.append(Sentence(sid, text, video, start))
    return out, errors
