"""``medgest study make`` end to end: bad input is one line per item, the rest is built
with the real voice (espeak-ng) and the real gesture makers (mimic on video, sgen)."""

import json

import pytest

from apps.cli import main

REF = "primock57_doctor_sentences.txt:primock57/day1_consultation01/0001.s6"


@pytest.mark.parametrize(
    "text,needle",
    [("", "is empty"), ("colour\nred\n", "must have an id column"), ("id\nown\n", "no usable sentence")],
)
def test_unusable_sentence_files_are_one_line(tmp_path, capsys, text, needle):
    f = tmp_path / "s.tsv"
    f.write_text(text)
    assert main(["study", "make", "--sentences", str(f), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert needle in err[-1] and "Traceback" not in "".join(err)


def test_bad_options_are_one_line(tmp_path, capsys):
    f = tmp_path / "s.tsv"
    f.write_text("id\ttext\na\thello\n")
    assert main(["study", "make", "--sentences", str(f), "--out", str(tmp_path), "--participants", "0"]) == 2
    assert main(["study", "serve", str(tmp_path / "nothing")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "participants" in err[0] and "no study folder" in err[1]


@pytest.mark.slow
def test_make_with_real_voice_and_gestures(tmp_path, capsys):
    f = tmp_path / "s.tsv"
    f.write_text(f"id\ttext\tvideo_start\n{REF}\t\t0.5\nown:9\t\t\nmine\tLift your right arm for me\t1.0\n")
    out = tmp_path / "study"
    args = ["study", "make", "--sentences", str(f), "--out", str(out), "--participants", "2", "--checks", "1"]
    assert main([*args, "--width", "160", "--height", "96", "--workers", "1"]) == 0
    cap = capsys.readouterr()
    bad = [ln for ln in cap.err.splitlines() if "own:9" in ln]
    assert len(bad) == 1 and bad[0].startswith("medgest study make: row 3 (id 'own:9'): unknown id")
    assert "study: 2 sentences, 10 clips, 2 participants" in cap.out
    manifest = json.loads((out / "private" / "manifest.json").read_text())
    for s in manifest["sentences"]:
        assert 0.8 < s["speech_s"] < 6
        assert s["fit"]["mimic"]["speech_s"] == s["fit"]["sgen"]["speech_s"] == pytest.approx(s["speech_s"], abs=1e-3)
    assert len(list((out / "clips").glob("*.mp4"))) == 10
