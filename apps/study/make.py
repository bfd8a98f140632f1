"""``medgest study make``: every clip of the study, the participants' orders, the manifest.

DIR/clips/         what participants see: opaque names, nothing else
DIR/playlists/     one order per participant (clip names and the question per block)
DIR/study.json     the questions and the scale (what the rating page shows)
DIR/private/       manifest.json (which clip is which sentence, condition, version, and
                   what each attention check asks for) and errors.txt; never served

A sentence whose clips cannot all be made is left out of the study with one line naming
it (a pair needs both conditions); the rest is built.
"""

from __future__ import annotations

import json
import logging
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from apps.study import design
from apps.study.clips import Gestures, Take, Voice, check_card, check_words, film, take, with_speech
from apps.study.sentences import Sentence
from services.motion.render import Renderer, View
from services.motion.safety import SafetyConfig

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class MakeOptions:
    participants: int = 26
    checks: int = 2  #: attention checks per block
    seed: int = 0
    fps: int = 25
    width: int = 1280
    height: int = 720
    workers: int = 0


@dataclass
class Made:
    clips: list[design.Clip]
    sentences: list[str]
    errors: list[str] = field(default_factory=list)


def _build_sentence(
    s: Sentence, clips: list[design.Clip], tk: Take, renderer: Renderer, out: Path, fps: int
) -> list[design.Clip]:
    done = []
    tmp = out / ".silent"
    tmp.mkdir(exist_ok=True)
    for cond in design.CONDITIONS:
        plan = tk.plans[cond]
        silent = next(c for c in clips if c.condition == cond and c.version == "silent")
        speech = next(c for c in clips if c.condition == cond and c.version == "speech")
        work = tmp / silent.name
        dur = film(plan, tk.speech_s, renderer, work, fps)
        with_speech(work, plan, tk.speech, tk.rate, dur, out / speech.name)
        shutil.move(str(work), out / silent.name)
        done += [silent, speech]
    return done


def _build_check(c: design.Clip, tk: Take, voice: Voice, renderer: Renderer, out: Path, fps: int) -> None:
    plan = tk.plans[c.gesture]
    assert c.expect is not None
    if c.version == "silent":
        film(
            plan,
            tk.speech_s,
            renderer,
            out / c.name,
            fps,
            overlay=check_card(c.expect, renderer.view.width, renderer.view.height),
        )
        return
    words, rate = voice(check_words(c.expect))  # the speech track asks for the rating instead of the sentence
    tmp = out / ".silent"
    tmp.mkdir(exist_ok=True)
    dur = film(plan, len(words) / rate, renderer, tmp / c.name, fps)
    with_speech(tmp / c.name, plan, words, rate, dur, out / c.name)
    (tmp / c.name).unlink()


def make(
    sentences: list[Sentence], out: Path, voice: Voice, gestures: Gestures, opts: MakeOptions, errors: list[str]
) -> Made:
    """Build the study into ``out``; ``errors`` (from reading the sentence file) are kept with the new ones."""
    clips_dir = out / "clips"
    for d in (clips_dir, out / "playlists", out / "private"):
        d.mkdir(parents=True, exist_ok=True)
    planned = design.plan([s.id for s in sentences], opts.checks, opts.seed)
    safety = SafetyConfig()
    built: list[design.Clip] = []
    takes: dict[str, Take] = {}
    errors = list(errors)
    view = View(width=opts.width, height=opts.height)
    with Renderer(view, opts.workers) as renderer:
        for s in sentences:
            mine = [c for c in planned if c.sentence == s.id and c.condition != "check"]
            try:
                tk = take(s, voice, gestures, safety)
                built += _build_sentence(s, mine, tk, renderer, clips_dir, opts.fps)
                takes[s.id] = tk
                log.info("sentence %s: 4 clips", s.id)
            except Exception as exc:  # one sentence's failure never stops the others
                errors.append(
                    f"sentence {s.id!r}: {type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
                )
                log.warning("%s", errors[-1])
                for c in mine:
                    (clips_dir / c.name).unlink(missing_ok=True)
        for c in (c for c in planned if c.condition == "check"):
            shown = takes.get(c.sentence) or (next(iter(takes.values())) if takes else None)
            if shown is None:
                errors.append(f"attention check {c.name}: no sentence was built to show")
                continue
            c = design.Clip(c.name, shown.sentence.id, c.condition, c.version, c.expect, c.gesture)
            try:
                _build_check(c, shown, voice, renderer, clips_dir, opts.fps)
                built.append(c)
            except Exception as exc:
                errors.append(f"attention check {c.name}: {type(exc).__name__}: {exc}")
                log.warning("%s", errors[-1])
    shutil.rmtree(clips_dir / ".silent", ignore_errors=True)
    kept, dropped = design.complete(built)
    errors += [f"sentence {sid!r}: left out, not all of its clips were made" for sid in dropped]
    sentence_ids = sorted({c.sentence for c in kept if c.condition != "check"})
    by_id = {s.id: s for s in sentences}
    rows = [
        {
            "id": sid,
            "text": by_id[sid].text,
            "video": str(by_id[sid].video),
            "video_start": by_id[sid].video_start,
            "speech_s": round(takes[sid].speech_s, 3),
            "fit": takes[sid].fits,
        }
        for sid in sentence_ids
    ]
    write_study(out, kept, rows, opts, errors)
    return Made(kept, sentence_ids, errors)


def write_study(
    out: Path, clips: list[design.Clip], sentences: list[dict], opts: MakeOptions, errors: list[str]
) -> None:
    """study.json, the playlists and the private manifest for the clips built."""
    built = {c.sentence for c in clips if c.condition != "check"}
    playlists = design.orders(clips, opts.participants, opts.seed) if built else {}
    (out / "playlists").mkdir(parents=True, exist_ok=True)
    (out / "private").mkdir(parents=True, exist_ok=True)
    for old in (out / "playlists").glob("*.json"):
        old.unlink()
    for pid, pl in playlists.items():
        (out / "playlists" / f"{pid}.json").write_text(json.dumps(pl, indent=1))
    public = {"questions": design.QUESTIONS, "scale": list(design.SCALE), "participants": sorted(playlists)}
    (out / "study.json").write_text(json.dumps(public, indent=2))
    manifest = {
        "options": opts.__dict__,
        "sentences": sentences,
        "clips": {c.name: c.row() for c in sorted(clips, key=lambda c: c.name)},
        "errors": errors,
    }
    (out / "private" / "manifest.json").write_text(json.dumps(manifest, indent=2))
    (out / "private" / "errors.txt").write_text("".join(e + "\n" for e in errors))
