import threading

import numpy as np
import pytest

from common import keys
from common.codec import decode, encode
from common.messages import Label, SpeechAct, Trajectory
from common.recording import McapRecorder, RecordingError, message_type, read, replay


def _label(i):
    return Label(
        robot="pepper1",
        utterance_id=f"u{i}",
        label=SpeechAct.NEITHER,
        confidence=1.0,
        backend="t",
        latency_ms=0.0,
        t0=0.0,
        t1=1.0,
    )


def test_record_then_read_back_in_order(tmp_path):
    path = tmp_path / "r.mcap"
    traj = Trajectory(robot="pepper1", utterance_id="u", source="sgen", times=[0.0, 1.0], angles=np.zeros((2, 12)))
    with McapRecorder(path) as rec:
        rec.add(keys.key("pepper1", keys.LABEL), encode(_label(1)), 1_000_000_000)
        rec.add(keys.key("pepper1", keys.SGEN_TRAJECTORY), encode(traj), 1_500_000_000)
        rec.add(keys.key("pepper1", keys.LABEL), encode(_label(2)), 2_000_000_000)
    msgs = list(read(path))
    assert [m.t_ns for m in msgs] == [1_000_000_000, 1_500_000_000, 2_000_000_000]
    assert decode(msgs[2].payload, Label).utterance_id == "u2"
    only = list(read(path, [keys.key("pepper1", keys.SGEN_TRAJECTORY)]))
    assert len(only) == 1 and message_type(only[0].payload) == "Trajectory"


def test_replay_keeps_spacing_scaled_by_speed():
    from common.recording import Recorded

    msgs = [Recorded("k", b"a", 0), Recorded("k", b"b", 2_000_000_000), Recorded("k", b"c", 3_000_000_000)]
    clock = [0.0]
    sent = []

    class FakeStop(threading.Event):
        def wait(self, timeout=None):  # advance a virtual clock instead of sleeping
            clock[0] += timeout or 0
            return False

    replay(msgs, lambda k, p: sent.append((clock[0], p)), speed=2.0, stop=FakeStop(), clock=lambda: clock[0])
    assert [p for _, p in sent] == [b"a", b"b", b"c"]
    assert [round(t, 6) for t, _ in sent] == [0.0, 1.0, 1.5]


def test_bad_recordings_are_explained(tmp_path):
    with pytest.raises(RecordingError, match="no such file"):
        list(read(tmp_path / "none.mcap"))
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"not an mcap file at all")
    with pytest.raises(RecordingError, match="not a readable MCAP"):
        list(read(bad))
    assert message_type(b"\x00\x01") == "unknown"
