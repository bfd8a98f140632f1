"""Exactly one outcome per utterance across a restart: the journal of ended utterances."""

from __future__ import annotations

import numpy as np

from services.motion.engine import Engine, EngineConfig
from services.motion.journal import Ended, Journal
from tests.motion.helpers import label


def test_ended_ids_are_bounded_and_newest_kept():
    e = Ended(keep=3)
    for uid in "abcd":
        e.add(uid)
    assert "a" not in e and all(u in e for u in "bcd") and len(e) == 3


def test_journal_survives_a_restart_and_compacts(tmp_path):
    path = tmp_path / "state" / "motion-pepper1.ended"
    j = Journal(path, keep=5)
    for i in range(12):
        j.add(f"u{i}")
    j.close()
    lines = path.read_text().splitlines()
    assert len(lines) <= 11 and lines[-1] == "u11"  # rewritten past twice its bound
    again = Journal(path, keep=5)
    assert [f"u{i}" in again for i in range(12)] == [False] * 7 + [True] * 5


def test_a_restarted_engine_ignores_what_it_already_ended(tmp_path):
    path = tmp_path / "motion-pepper1.ended"
    first = Engine(EngineConfig(), active=False, ended=Journal(path))
    first.on_label(label("u1", "NEITHER"), now=0.0)  # inactive: dropped, one outcome
    assert first.counters["dropped"] == 1
    restarted = Engine(EngineConfig(), active=True, ended=Journal(path))
    restarted.on_label(label("u1", "NEITHER"), now=1.0)  # re-delivered from history
    assert restarted.counters["duplicate_labels"] == 1 and restarted.counters["dropped"] == 0
    assert "u1" not in restarted.pending and not restarted.queue
    assert np.all(np.isfinite(restarted.pose))
