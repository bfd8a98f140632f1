"""The sentence file: each bad row is one line naming it; good rows are kept."""

import pytest

from apps.study.sentences import SentenceFileError, load
from common.paths import shared_dir

SHARED = shared_dir()
REF = "primock57_doctor_sentences.txt:primock57/day1_consultation01/0001.s6"


def test_rows_and_their_errors(tmp_path):
    video = tmp_path / "clinician.mp4"
    video.write_bytes(b"x")
    f = tmp_path / "s.tsv"
    f.write_text(
        "id\ttext\tvideo\tvideo_start\n"
        "own1\tTake a deep breath in for me\tclinician.mp4\t1.5\n"
        f"{REF}\t\t\t\n"
        "own2\t\t\t\n"
        "primock57_doctor_sentences.txt:nope/0001\t\t\t\n"
        "nofile.txt:x\t\t\t\n"
        "own1\tagain\t\t\n"
        "own3\thello\tmissing.mp4\t\n"
        "own4\thello\t\tsoon\n"
    )
    got, errors = load(f, SHARED)
    assert [s.id for s in got] == ["own1", REF]
    assert got[0].video == video and got[0].video_start == 1.5 and got[0].text == "Take a deep breath in for me"
    assert got[1].text.startswith("Good morning") and got[1].video.name == "raise_arm_thumbs_up.mp4"
    assert len(errors) == 6 and all("\n" not in e for e in errors)
    assert "'own2'" in errors[0] and "empty text" in errors[0]
    assert "unknown id" in errors[1] and "nope/0001" in errors[1]
    assert "unknown id" in errors[2] and "nofile.txt" in errors[2]
    assert "duplicate" in errors[3] and "missing.mp4" in errors[4] and "not a number" in errors[5]


@pytest.mark.parametrize("text", ["", "text\tvideo\nhello\tx\n", "id\tcolour\n"])
def test_unusable_files_are_one_line(tmp_path, text):
    f = tmp_path / "s.tsv"
    f.write_text(text)
    with pytest.raises(SentenceFileError) as e:
        load(f, SHARED)
    assert "\n" not in str(e.value)
