"""``study make`` with a fake voice and fake gestures (real rendering, small pictures)."""

import json
import subprocess

import numpy as np
import pytest

from apps.study.clips import _track
from apps.study.make import MakeOptions, make
from apps.study.sentences import Sentence
from common.paths import shared_data
from tests.media import video_frame
from tests.study import fakes

VIDEO = shared_data("video", "raise_arm_thumbs_up.mp4")


def _streams(path):
    out = subprocess.run(
        ["ffprobe", "-v", "error", "-show_entries", "stream=codec_type:format=duration", "-of", "json", str(path)],
        capture_output=True,
        text=True,
        check=True,
    )
    d = json.loads(out.stdout)
    return sorted(s["codec_type"] for s in d["streams"]), float(d["format"]["duration"])


def _frame(path, at):
    return video_frame(path, at, 160, 90)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    sentences = [
        Sentence("a", "take a deep breath in for me please", VIDEO),
        Sentence("b", "please mute the television", VIDEO),  # the fake voice fails on it
        Sentence("c", "how are you feeling today", VIDEO),
    ]
    gestures = fakes.Gestures()
    opts = MakeOptions(participants=4, checks=2, seed=7, width=160, height=90, workers=1)
    made = make(sentences, out, fakes.voice, gestures, opts, ["row 5 (id 'x'): unknown id"])
    return out, made, gestures


def test_a_bad_sentence_is_named_and_the_rest_is_built(study):
    out, made, _ = study
    assert made.sentences == ["a", "c"]
    assert made.errors[0] == "row 5 (id 'x'): unknown id"
    assert len(made.errors) == 2 and "'b'" in made.errors[1] and "mute" in made.errors[1]
    names = {p.name for p in (out / "clips").iterdir()}
    assert names == {c.name for c in made.clips} and len(names) == 2 * 4 + 2 * 2
    manifest = json.loads((out / "private" / "manifest.json").read_text())
    assert set(manifest["clips"]) == names and not any(v["sentence"] == "b" for v in manifest["clips"].values())
    assert (out / "private" / "errors.txt").read_text().count("\n") == 2
    for pl in (out / "playlists").glob("*.json"):
        trials = [t for b in json.loads(pl.read_text())["blocks"] for t in b["trials"]]
        assert set(trials) == names


def test_silent_and_speech_versions_of_one_gesture(study):
    out, made, gestures = study
    manifest = json.loads((out / "private" / "manifest.json").read_text())
    by = {(c["sentence"], c["condition"], c["version"]): n for n, c in manifest["clips"].items()}
    silent, dur_s = _streams(out / "clips" / by[("a", "mimic", "silent")])
    speech, dur_p = _streams(out / "clips" / by[("a", "mimic", "speech")])
    assert silent == ["video"] and speech == ["audio", "video"] and abs(dur_s - dur_p) < 0.1
    speech_s = next(s["speech_s"] for s in manifest["sentences"] if s["id"] == "a")
    assert speech_s == pytest.approx(0.25 * 8)
    fit = next(s["fit"] for s in manifest["sentences"] if s["id"] == "a")
    assert fit["mimic"]["planned_s"] == pytest.approx(speech_s, abs=0.05)  # 7.8 s of clinician fitted to 2 s
    assert ("mimic", "a", speech_s) in gestures.calls
    a = _frame(out / "clips" / by[("a", "mimic", "silent")], 1.0)
    b = _frame(out / "clips" / by[("a", "sgen", "silent")], 1.0)
    assert np.abs(a.astype(int) - b.astype(int)).sum(axis=2).max() > 60  # two different gestures on screen


def test_a_silent_attention_check_shows_its_request(study):
    out, _, _ = study
    manifest = json.loads((out / "private" / "manifest.json").read_text())
    check = next(n for n, c in manifest["clips"].items() if c["condition"] == "check" and c["version"] == "silent")
    c = manifest["clips"][check]
    plain = next(
        n
        for n, d in manifest["clips"].items()
        if d["sentence"] == c["sentence"] and d["condition"] == c["gesture"] and d["version"] == "silent"
    )
    _, dur = _streams(out / "clips" / check)
    mid_check, mid_plain = _frame(out / "clips" / check, dur / 2), _frame(out / "clips" / plain, dur / 2)
    assert mid_check[40:50, 60:100].mean() < mid_plain[40:50, 60:100].mean() - 40  # the dark card is there
    speech_check = next(
        n for n, c in manifest["clips"].items() if c["condition"] == "check" and c["version"] == "speech"
    )
    assert _streams(out / "clips" / speech_check)[0] == ["audio", "video"]


def test_speech_is_placed_at_the_gesture_start():
    track = _track(np.full(800, 1000, np.int16), 16000, 0.3, 1.0)
    assert len(track) == 16000 and track[4799] == 0 and track[4800] == 1000 and track[5599] == 1000 and track[5600] == 0
    assert len(_track(np.ones(32000, np.int16), 16000, 0.5, 1.0)) == 16000  # cut at the clip's end
