"""Names reveal nothing; orders are balanced and random; the checks are where they should be."""

import random
import re
from collections import Counter

from apps.study import design


def _clips(n=6, checks=2, seed=0, names=None):
    return design.plan([f"s{i}" for i in range(n)], checks, seed, names)


def test_every_sentence_has_four_clips_and_names_reveal_nothing():
    clips = _clips()
    assert len(clips) == 6 * 4 + 2 * 2
    assert all(re.fullmatch(r"[0-9a-f]{12}\.mp4", c.name) for c in clips)
    assert len({c.name for c in clips}) == len(clips)
    per = Counter((c.sentence, c.condition, c.version) for c in clips if c.condition != "check")
    assert set(per.values()) == {1} and len(per) == 24
    checks = [c for c in clips if c.condition == "check"]
    assert all(c.expect is not None and 0 <= c.expect <= 10 for c in checks)
    key = lambda c: (c.sentence, c.condition, c.version, c.gesture, c.expect or -1)  # noqa: E731
    a, b = _clips(seed=0), _clips(seed=0)
    assert sorted(map(key, a)) == sorted(map(key, b))  # the same study ...
    assert not {c.name for c in a} & {c.name for c in b}  # ... under names the seed does not give away
    assert _clips(names=random.Random(1)) == _clips(names=random.Random(1))


def test_orders_are_balanced_across_participants():
    clips = _clips()
    info = {c.name: c for c in clips}
    orders = design.orders(clips, 8, seed=0)
    assert list(orders) == [f"P{i:03d}" for i in range(1, 9)]
    first_block = Counter(o["blocks"][0]["question"] for o in orders.values())
    assert first_block == {"humanlike": 4, "appropriate": 4}
    mimic_first = Counter()
    for o in orders.values():
        for blk in o["blocks"]:
            version = design.QUESTIONS[blk["question"]]["version"]
            trials = [info[n] for n in blk["trials"]]
            assert all(c.version == version for c in trials)  # silent clips for human-likeness only
            real = [c for c in trials if c.condition != "check"]
            assert len(real) == 12 and all(c.condition != "check" for c in trials[:2])
            half = {c.sentence for c in real[:6]}
            assert len(half) == 6  # each sentence once in each half: its two versions never side by side
            for c in real[:6]:
                mimic_first[c.sentence] += c.condition == "mimic"
    assert set(mimic_first.values()) == {8}  # mimic first in half of the 16 blocks, for every sentence


def test_orders_differ_between_participants_and_hold_no_labels():
    clips = _clips()
    orders = design.orders(clips, 4, seed=0)
    seqs = [tuple(o["blocks"][0]["trials"]) for o in orders.values()]
    assert len(set(seqs)) == 4
    text = repr(orders)
    assert "mimic" not in text and "sgen" not in text and "check" not in text


def test_complete_drops_a_sentence_missing_a_clip():
    clips = _clips(n=3)
    gone = next(c for c in clips if c.sentence == "s1" and c.condition == "sgen" and c.version == "speech")
    kept, dropped = design.complete([c for c in clips if c is not gone])
    assert dropped == ["s1"] and not any(c.sentence == "s1" and c.condition != "check" for c in kept)
