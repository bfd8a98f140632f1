"""The study's design, pure: which clips exist, their opaque names, and each
participant's balanced, randomised order (GENEA 2023's protocol, the paper's two questions).

Two blocks per participant, one per question: human-likeness rates the silent clips,
appropriateness the clips with speech. Every sentence appears in both conditions
(mimic, sgen) in each block. Balance: the block order alternates between participants;
which condition of a sentence comes first alternates between participants and
between sentences, and a sentence's second condition is shown only after every
sentence's first (so the two are never side by side); within those halves the order is
random. Attention checks (a clip that asks for a given rating, on screen or, with speech,
as its speech track instead of the sentence) go at random places after the first two trials.
"""

from __future__ import annotations

import random
from dataclasses import asdict, dataclass

CONDITIONS = ("mimic", "sgen")
QUESTIONS = {
    "humanlike": {
        "version": "silent",
        "text": "How human-like is the robot's movement?",
        "low": "not at all human-like",
        "high": "completely human-like",
    },
    "appropriate": {
        "version": "speech",
        "text": "How appropriate are the robot's gestures for what it says?",
        "low": "not at all appropriate",
        "high": "completely appropriate",
    },
}
SCALE = (0, 10)


@dataclass(frozen=True)
class Clip:
    name: str  #: file name, reveals nothing
    sentence: str  #: the sentence id (a check: the sentence whose gesture it shows)
    condition: str  #: mimic | sgen | check
    version: str  #: silent | speech
    expect: int | None = None  #: the rating an attention check asks for
    gesture: str = ""  #: for a check: which condition's gesture it shows

    def row(self) -> dict:
        return asdict(self)


def plan(sentence_ids: list[str], checks: int, seed: int, names: random.Random | None = None) -> list[Clip]:
    """Every clip to build: 4 per sentence and ``checks`` per block. The names come from
    the system's randomness (``names`` for tests), not from the seed, so knowing the seed
    and this code does not tell which clip is which; the manifest keeps the mapping."""
    rng = names if names is not None else random.SystemRandom()
    used: set[str] = set()

    def name() -> str:
        while True:
            n = f"{rng.getrandbits(48):012x}.mp4"
            if n not in used:
                used.add(n)
                return n

    clips = [
        Clip(name(), sid, cond, version)
        for sid in sentence_ids
        for cond in CONDITIONS
        for version in ("silent", "speech")
    ]
    if sentence_ids:
        vrng = random.Random(f"checks-{seed}")
        for version in ("silent", "speech"):
            for k in range(checks):
                value = vrng.choice([v for v in range(SCALE[0], SCALE[1] + 1) if v not in (5,)])
                sid = sentence_ids[(k * 7 + (version == "speech")) % len(sentence_ids)]
                clips.append(Clip(name(), sid, "check", version, value, CONDITIONS[k % 2]))
    rng.shuffle(clips)  # the manifest's order reveals nothing either
    return clips


def complete(clips: list[Clip]) -> tuple[list[Clip], list[str]]:
    """Keep the sentences whose four clips were all built (a pair needs both conditions)."""
    have: dict[str, set[tuple[str, str]]] = {}
    for c in clips:
        if c.condition != "check":
            have.setdefault(c.sentence, set()).add((c.condition, c.version))
    full = {s for s, v in have.items() if len(v) == 2 * len(CONDITIONS)}
    dropped = sorted(set(have) - full)
    return [c for c in clips if c.condition == "check" or c.sentence in full], dropped


def participant_id(i: int) -> str:
    return f"P{i + 1:03d}"


def orders(clips: list[Clip], participants: int, seed: int) -> dict[str, dict]:
    """Each participant's playlist: two blocks of clip names (nothing else about them)."""
    sentences = sorted({c.sentence for c in clips if c.condition != "check"})
    by_key = {(c.sentence, c.condition, c.version): c.name for c in clips if c.condition != "check"}
    out = {}
    for p in range(participants):
        rng = random.Random(f"order-{seed}-{p}")
        blocks = []
        for question, q in QUESTIONS.items():
            version = q["version"]
            first, second = [], []
            for i, sid in enumerate(sentences):
                a, b = CONDITIONS if (i + p) % 2 == 0 else CONDITIONS[::-1]
                first.append(by_key[(sid, a, version)])
                second.append(by_key[(sid, b, version)])
            rng.shuffle(first)
            rng.shuffle(second)
            trials = first + second
            for c in sorted(
                (c for c in clips if c.condition == "check" and c.version == version),
                key=lambda c: (c.sentence, c.gesture, c.expect or 0),
            ):
                trials.insert(rng.randint(min(2, len(trials)), len(trials)), c.name)
            blocks.append({"question": question, "trials": trials})
        if p % 2 == 1:
            blocks.reverse()
        out[participant_id(p)] = {"participant": participant_id(p), "blocks": blocks}
    return out
