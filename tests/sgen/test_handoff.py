"""The external-generator hand-off through a folder: request files, BVH pick-up,
timeout and bad-BVH fallbacks."""

from __future__ import annotations

import json
import threading
import wave

import numpy as np
import pytest

from common.joints import INDEX, VMAX, within_limits
from services.sgen.config import Settings
from services.sgen.generators import BVHFolderGenerator, GestureRequest, make_generator
from services.sgen.handoff import BVHInbox, file_stem, inbox_key
from tests.sgen.bvhgen import bvh_text

X, Y, Z = np.eye(3)
UP = {"Left": (Y, Y), "Right": (-Y, -Y)}  # left arm raised, right arm down


def request(uid="utt-1", dur=2.0):
    audio = (np.random.default_rng(1).normal(0, 2000, int(dur * 16000))).astype(np.int16)
    return GestureRequest(uid, "hello there", audio, 16000, dur, seed=5, robot="pepper1", t0=10.0, t1=10.0 + dur)


def gen(tmp_path, **kw):
    s = Settings(generator="bvh-folder", handoff_dir=tmp_path, bvh_timeout_s=kw.pop("timeout", 5.0), **kw)
    inbox = BVHInbox(tmp_path, keep_files=s.keep_files)
    return make_generator(s, inbox), inbox


def test_bvh_from_the_folder_is_retargeted_and_fit(tmp_path):
    g, _ = gen(tmp_path, keep_files=True)
    assert isinstance(g, BVHFolderGenerator)
    (tmp_path / "utt-1.bvh").write_text(bvh_text([UP] * 180))  # 3 s at 60 fps
    out = g.generate(request(dur=2.0))
    assert out.info["generator"] == "bvh-folder" and out.info["origin"].endswith("utt-1.bvh")
    assert out.info["skeleton"] == "sg72" and "fallback" not in out.info
    assert out.times[0] == 0 and abs(out.times[-1] - 2.0) < 1e-9
    assert within_limits(out.angles)
    assert np.all(np.abs(np.diff(out.angles, axis=0)) / np.diff(out.times)[:, None] <= VMAX + 1e-9)
    mid = out.angles[len(out.times) // 2]
    assert mid[INDEX["LShoulderPitch"]] < -1.0 and mid[INDEX["RShoulderPitch"]] > 1.2  # left up, right down
    meta = json.loads((tmp_path / "utt-1.json").read_text())
    assert meta["utterance_id"] == "utt-1" and meta["duration_s"] == 2.0 and meta["answer"] == "utt-1.bvh"
    with wave.open(str(tmp_path / "utt-1.wav")) as w:
        assert w.getframerate() == 16000 and w.getnframes() == 32000 and w.getsampwidth() == 2


def test_bvh_arriving_later_through_the_inbox(tmp_path):
    g, inbox = gen(tmp_path)
    req = request("utt/2")  # not a safe file name: the stem is sanitised
    assert file_stem("utt/2") == "utt_2" and file_stem("../x") == "_._x"
    done = threading.Event()
    result = {}

    def call():
        result["out"] = g.generate(req)
        done.set()

    threading.Thread(target=call, daemon=True).start()
    # the request appears, then the "generator" answers on the bus inbox
    from tests.sgen.conftest import wait_until

    assert wait_until(lambda: (tmp_path / "utt_2.json").exists())
    inbox.put(inbox_key("pepper2", "utt/2"), bvh_text([UP] * 60), origin="other robot")  # not ours
    inbox.put(inbox_key("pepper1", "utt/2"), bvh_text([UP] * 60), origin="medgest/pepper1/sgen/bvh/utt/2")
    assert done.wait(10)
    assert result["out"].info["origin"].startswith("medgest/")
    assert not (tmp_path / "utt_2.json").exists() and not (tmp_path / "utt_2.wav").exists()  # cleaned


def test_timeout_and_bad_bvh_fall_back_to_embedded(tmp_path):
    g, _ = gen(tmp_path, timeout=0.2)
    out = g.generate(request("late"))
    assert out.info["generator"] == "embedded" and "no BVH" in out.info["fallback"]
    assert within_limits(out.angles) and abs(out.times[-1] - 2.0) < 1e-9
    (tmp_path / "broken.bvh").write_text("HIERARCHY\nROOT Hips\n{\n")
    out = g.generate(request("broken"))
    assert "bad BVH" in out.info["fallback"]
    assert not (tmp_path / "broken.bvh").exists()


def test_no_fallback_raises(tmp_path):
    g, _ = gen(tmp_path, timeout=0.1, fallback_embedded=False)
    with pytest.raises(RuntimeError, match="no BVH"):
        g.generate(request("never"))
