"""``medgest sgen retarget | generate | report``: files out, one-line errors with exit 2."""

from __future__ import annotations

import json

import numpy as np
import pytest
import soundfile as sf

from apps.cli import main
from common import trajfile
from common.joints import within_limits
from common.paths import shared_data
from tests.sgen.bvhgen import bvh_text

CMU = shared_data("bvh", "cmu_141_16_wave_hello.bvh")
X, Y, Z = np.eye(3)


@pytest.fixture
def wav(speech, tmp_path):
    text, x, sr = speech[4]
    p = tmp_path / "s.wav"
    sf.write(str(p), x, sr, subtype="PCM_16")
    return p, text


def test_retarget_generate_report(tmp_path, wav, capsys):
    bvh = tmp_path / "pose.bvh"
    bvh.write_text(bvh_text([{"Left": (Z, Z), "Right": (-Y, Z)}] * 120))
    out = tmp_path / "r.json"
    assert main(["sgen", "retarget", str(bvh), "--out", str(out), "--every", "12"]) == 0
    d = trajfile.load(out)
    assert np.allclose(d.times, np.r_[np.arange(0, 120, 12), 119] / 60, atol=1e-4)
    assert d.info["skeleton"] == "sg72" and within_limits(d.angles)
    assert main(["sgen", "retarget", str(bvh), "--out", str(out), "--rate", "10", "--skeleton", "generic"]) == 0
    assert len(trajfile.load(out).times) == 21
    p, text = wav
    g = tmp_path / "g.json"
    assert main(["sgen", "generate", str(p), "--text", text, "--out", str(g), "--seed", "4"]) == 0
    d = trajfile.load(g)
    assert d.info["seed"] == 4 and within_limits(d.angles)
    rep = tmp_path / "rep.json"
    capsys.readouterr()
    assert main(["sgen", "report", str(g), "--audio", str(p), "--json", str(rep)]) == 0
    assert "beat alignment" in capsys.readouterr().out
    r = json.loads(rep.read_text())
    assert r["beat_alignment"]["score"] > r["beat_alignment"]["random_baseline"]
    assert r["frac_frames_at_limit"] == 0 and r["over_vmax_joints"] == []


@pytest.mark.skipif(not CMU.exists(), reason="shared BVH not present")
def test_retarget_shared_cmu(tmp_path):
    out = tmp_path / "cmu.json"
    assert main(["sgen", "retarget", str(CMU), "--out", str(out)]) == 0
    assert trajfile.load(out).info["skeleton"] == "cmu"


def test_bad_input_is_one_line_exit_2(tmp_path, wav, capsys):
    junk = tmp_path / "junk.bvh"
    junk.write_text("hello")
    p, _ = wav
    cases = [
        ["sgen", "retarget", str(junk), "--out", str(tmp_path / "o.json")],
        ["sgen", "retarget", str(tmp_path / "missing.bvh"), "--out", str(tmp_path / "o.json")],
        ["sgen", "retarget", str(junk), "--out", str(tmp_path / "o.json"), "--rate", "0"],
        ["sgen", "generate", str(junk), "--out", str(tmp_path / "o.json")],
        ["sgen", "generate", str(p), "--out", str(tmp_path / "o.json"), "--amplitude", "9"],
        ["sgen", "generate", str(p), "--out", str(tmp_path / "no" / "dir" / "o.json")],
        ["sgen", "report", str(junk)],
        ["sgen", "report", str(junk), "--audio", str(p)],
    ]
    for argv in cases:
        capsys.readouterr()
        assert main(argv) == 2, argv
        err = capsys.readouterr().err.strip()
        assert err.startswith("medgest sgen:") and "\n" not in err and "Traceback" not in err, (argv, err)
