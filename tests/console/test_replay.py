"""A recording on a timeline: the committed test recordings, seeked and played."""

from __future__ import annotations

import threading
from pathlib import Path

import pytest

from apps.console.model import ConsoleState
from apps.console.replay import Replay, load, robots_in
from common.codec import encode
from common.recording import McapRecorder, RecordingError, read
from tests.console.helpers import outcome

RECORDINGS = Path(__file__).parents[1] / "recordings"


@pytest.fixture
def recording(tmp_path) -> Path:
    """utterances + labels of the committed recordings, one outcome each, and one undecodable message."""
    msgs = [*read(RECORDINGS / "utterances.mcap"), *read(RECORDINGS / "labels_trajectories.mcap")]
    msgs.sort(key=lambda m: m.t_ns)
    out = tmp_path / "r.mcap"
    with McapRecorder(out) as rec:
        for m in msgs:
            rec.add(m.key, m.payload, m.t_ns)
        rec.add("medgest/pepper1/gsd/label", b"\x00garbage", msgs[-1].t_ns + 1)
        for m in msgs:
            if m.key.endswith("/gsd/label"):
                from common.codec import decode
                from common.messages import Label

                uid = decode(m.payload, Label).utterance_id
                rec.add("medgest/pepper1/motion/outcome", encode(outcome(uid)), msgs[-1].t_ns + 2_000_000_000)
    return out


def test_seek_shows_the_recording_as_it_stood(recording):
    entries, skipped = load(recording)
    assert skipped == 1 and robots_in(entries) == ["pepper1"]
    cs = ConsoleState(["pepper1"])
    r = Replay(cs, entries, str(recording), skipped)
    r.seek(r.duration)
    rows = cs.delta(0)[1]["robots"]["pepper1"]["utterances"]
    n_labels = sum(1 for e in entries if type(e.msg).__name__ == "Label")
    assert len(rows) >= n_labels > 0
    assert all(row["label"] and row["status"] == "executed" for row in rows)
    services = cs.delta(0)[1]["robots"]["pepper1"]["services"]
    assert {"asr", "gsd", "motion"} <= {s for s, v in services.items() if v["alive"]}
    first_label = next(e.t for e in entries if type(e.msg).__name__ == "Label")
    r.seek(first_label)  # backwards: rebuilt from the start
    rows = cs.delta(0)[1]["robots"]["pepper1"]["utterances"]
    assert sum(1 for row in rows if row["label"]) == 1 and all(row["status"] != "executed" for row in rows)
    info = r.info()
    assert info["t"] == pytest.approx(first_label, abs=1e-3) and info["skipped"] == 1 and info["shown"] < len(entries)


def test_play_runs_to_the_end(recording):
    entries, _ = load(recording)
    cs = ConsoleState(["pepper1"])
    r = Replay(cs, entries)
    r.seek(0.0)
    done = threading.Event()
    cs.add_listener(lambda: done.set() if r.info()["shown"] == len(entries) else None)
    r.play(16.0)
    assert done.wait(30)
    r.close()
    assert r.info()["t"] == pytest.approx(r.duration, abs=1e-3)


def test_a_file_that_is_not_a_recording_is_one_line(tmp_path):
    bad = tmp_path / "x.mcap"
    bad.write_bytes(b"not mcap at all")
    with pytest.raises(RecordingError, match="not a readable MCAP"):
        load(bad)
    with pytest.raises(RecordingError, match="no such file"):
        load(tmp_path / "missing.mcap")
