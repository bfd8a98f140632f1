"""Camera frame times judged against the stream's own frames: a stray stamp is rejected
alone, a camera clock that really changed is followed after a run of agreeing frames."""

import numpy as np
import pytest

from common.messages import CameraFrame, Label, SpeechAct
from services.mimic.config import Settings
from services.mimic.core import FrameRejected, MimicCore
from services.mimic.timeline import FrameOutOfLine, FrameTimeline

T0 = 1_700_000_000.0
IMG = np.zeros((16, 16, 3), np.uint8)


class NoPerson:
    def process(self, rgb):
        return None


def frame(seq: int, t: float) -> CameraFrame:
    return CameraFrame(robot="pepper1", seq=seq, t=t, image=IMG)


def feed(core: MimicCore, times) -> list[str]:
    """'ok' or 'rejected' per frame."""
    out = []
    for i, t in enumerate(times):
        try:
            core.process_frame(frame(i, t))
            out.append("ok")
        except FrameRejected:
            out.append("rejected")
    return out


def test_one_far_future_frame_is_rejected_and_the_stream_goes_on():
    core = MimicCore(Settings(), NoPerson())
    times = [T0 + i / 25 for i in range(50)]
    got = feed(core, times[:25] + [1e12] + times[25:])
    assert got == ["ok"] * 25 + ["rejected"] + ["ok"] * 25
    assert core.buffer.latest_t == times[-1] and core.stats()["frames_out_of_line"] == 1
    label = Label(
        robot="pepper1",
        utterance_id="u",
        label=SpeechAct.CONSENT,
        confidence=1,
        backend="t",
        latency_ms=0,
        t0=T0 + 1.0,
        t1=T0 + 1.9,
    )
    tr = core.trajectory_for(label, wait_s=0)
    assert tr is not None and tr.info["frames"] == 23  # the window still has its frames


def test_a_far_future_first_frame_is_left_behind_after_a_run_of_agreeing_frames():
    core = MimicCore(Settings(reanchor_frames=15), NoPerson())
    times = [T0 + i / 25 for i in range(40)]
    got = feed(core, [1e12] + times)
    assert got == ["ok"] + ["rejected"] * 14 + ["ok"] * 26  # the 15th agreeing frame re-anchors
    assert core.buffer.earliest_t == times[14] and core.buffer.latest_t == times[-1]
    assert core.stats()["timeline_reanchored"] == 1 and core.stats()["frames_out_of_line"] == 14


def test_a_camera_clock_stepped_back_is_followed_with_a_fresh_buffer():
    core = MimicCore(Settings(reanchor_frames=5), NoPerson())
    before = [T0 + 100 + i / 25 for i in range(10)]
    after = [T0 + i / 25 for i in range(10)]
    assert feed(core, before + after) == ["ok"] * 10 + ["rejected"] * 4 + ["ok"] * 6
    assert core.buffer.earliest_t == after[4] and len(core.buffer) == 6


def test_scattered_stray_frames_never_re_anchor():
    tl = FrameTimeline(max_jump_s=10.0, reanchor_frames=3)
    t = T0
    for i in range(30):
        t += 0.04
        assert tl.check(t) == "take"
        if i % 3 == 0:  # a hostile frame between real ones, far from them and from each other
            with pytest.raises(FrameOutOfLine):
                tl.check(1e12 + i * 100)
    assert tl.rejected == 10 and tl.reanchored == 0 and tl.latest == t


@pytest.mark.parametrize("t", [T0 - 0.001, T0, T0 + 10.5, -1e9])
def test_frames_not_after_or_too_far_after_are_rejected_with_why(t):
    tl = FrameTimeline(max_jump_s=10.0)
    tl.check(T0)
    with pytest.raises(FrameOutOfLine, match="latest frame t="):
        tl.check(t)
    assert tl.check(T0 + 0.04) == "take"
