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


def test_the_control_loop_only_writes_and_sync_fsyncs_once_for_what_was_written(tmp_path, monkeypatch):
    import os

    synced: list[int] = []
    real_fsync = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(fd), real_fsync(fd)))
    path = tmp_path / "motion-pepper1.ended"
    j = Journal(path)
    j.hear("u1", 1_700_000_000.0)
    j.start("u1")
    j.add("u1")
    assert synced == []  # what the 50 Hz loop calls never waits on the disk
    assert path.read_text().splitlines()[-1] == "u1"  # but it is written: a kill -9 keeps it
    j.sync()
    j.sync()  # nothing new: no second fsync
    assert len(synced) == 1
    j.add("u2")
    j.close()
    assert len(synced) == 2 and "u2" in Journal(path)
