"""A study folder without clips, and answers with a known effect, for the analysis tests."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from apps.study import design
from apps.study.answers import FIELDS
from apps.study.make import MakeOptions, write_study


def fake_study(root: Path, sentences: int = 8, participants: int = 24, checks: int = 2, seed: int = 1) -> dict:
    ids = [f"s{i}" for i in range(sentences)]
    clips = design.plan(ids, checks, seed)
    write_study(root, clips, [{"id": i} for i in ids], MakeOptions(participants, checks, seed), [])
    return json.loads((root / "private" / "manifest.json").read_text())


def answer(
    root: Path,
    effect: dict[str, float],
    seed: int = 0,
    noise: float = 1.5,
    cheaters: tuple[str, ...] = (),
) -> None:
    """Ratings = 5 + participant bias + sentence bias + (effect if mimic) + noise, rounded
    and clipped to 0-10; attention checks answered as asked, except by ``cheaters``, who
    rate every clip at random (and so fail their checks)."""
    rng = np.random.default_rng(seed)
    clips = json.loads((root / "private" / "manifest.json").read_text())["clips"]
    sent_bias = {c["sentence"]: rng.normal(0, 0.7) for c in clips.values()}
    rows = []
    for pl in sorted((root / "playlists").glob("*.json")):
        p = json.loads(pl.read_text())
        pid, bias = p["participant"], rng.normal(0, 0.8)
        for b, blk in enumerate(p["blocks"]):
            for t, name in enumerate(blk["trials"]):
                c = clips[name]
                if pid in cheaters:
                    r = int(rng.integers(0, 11))
                elif c["condition"] == "check":
                    r = c["expect"]
                else:
                    mu = (
                        5
                        + bias
                        + sent_bias[c["sentence"]]
                        + (effect[blk["question"]] if c["condition"] == "mimic" else 0)
                    )
                    r = int(np.clip(np.round(mu + rng.normal(0, noise)), 0, 10))
                rows.append(
                    {
                        "time": "t",
                        "participant": pid,
                        "block": b,
                        "question": blk["question"],
                        "trial": t,
                        "clip": name,
                        "rating": r,
                    }
                )
    with (root / "answers.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
