"""The dataset pipeline: resolve/report on hand-made files, and one real run (Whisper on
a real recording, clips cut by FFmpeg, the embedded model vs an LLM behind the Ollama wire format)."""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import pytest

from common.cliargs import UsageError
from common.paths import shared_data
from services.gsd.dataset import DatasetError, find_media, resolve

SHARED_AUDIO = shared_data("audio", "jfk.flac")


def write_tsv(path: Path, rows: list[list[str]]) -> None:
    path.write_text("".join("\t".join(r) + "\n" for r in rows))


def test_resolve_takes_unanimous_or_human_labels_and_reports(tmp_path):
    write_tsv(
        tmp_path / "sentences.tsv",
        [
            ["id", "file", "t0", "t1", "clip", "text", "a", "b"],
            ["v-0", "v.mp4", "0", "1", "", "Lie down please.", "INSTRUCTION", "INSTRUCTION"],
            ["v-1", "v.mp4", "1", "2", "", "May I look?", "CONSENT", "NEITHER"],
            ["v-2", "v.mp4", "2", "3", "", "Hello.", "NEITHER", "NEITHER"],
            ["v-3", "v.mp4", "3", "4", "", "Cough for me.", "NEITHER", "INSTRUCTION"],
        ],
    )
    write_tsv(
        tmp_path / "disagreements.tsv",
        [
            ["id", "text", "a", "b", "human"],
            ["v-1", "May I look?", "CONSENT", "NEITHER", ""],
            ["v-3", "Cough for me.", "NEITHER", "INSTRUCTION", "instruction"],
        ],
    )
    with pytest.raises(DatasetError, match="1 sentence.*still need a human label"):
        resolve(tmp_path)
    write_tsv(
        tmp_path / "disagreements.tsv",
        [
            ["id", "text", "a", "b", "human"],
            ["v-1", "May I look?", "CONSENT", "NEITHER", "CONSENT"],
            ["v-3", "Cough for me.", "NEITHER", "INSTRUCTION", "INSTRUCTION"],
        ],
    )
    rep = resolve(tmp_path)
    assert rep["disagreement_rate"] == 0.5 and rep["pairwise_agreement"] == {"a~b": 0.5}
    assert rep["agreement_with_human_on_disputed"] == {"a": 0.5, "b": 0.5}
    assert rep["agreement_with_final_labels"] == {"a": 0.75, "b": 0.75}
    assert rep["final_counts"] == {"CONSENT": 1, "INSTRUCTION": 2, "NEITHER": 1}
    lines = (tmp_path / "dataset.tsv").read_text().splitlines()
    assert lines[0] == "text\tlabel" and lines[2] == "May I look?\tCONSENT"
    assert json.loads((tmp_path / "report.json").read_text()) == rep


def test_bad_inputs_are_one_line_errors(tmp_path):
    with pytest.raises(DatasetError, match="no video or audio"):
        find_media(tmp_path)
    with pytest.raises(DatasetError, match="does not exist"):
        resolve(tmp_path)


@pytest.mark.slow
@pytest.mark.skipif(not SHARED_AUDIO.is_file(), reason="shared audio not mounted")
def test_build_then_resolve_on_a_real_recording(tmp_path, fake_ollama):
    from apps.dataset import _build, _resolve

    media = tmp_path / "in"
    media.mkdir()
    (media / "speech.flac").write_bytes(SHARED_AUDIO.read_bytes())
    fake_ollama.answers.extend(["Classification: INSTRUCTION\nReasoning: x"] * 10)
    out = tmp_path / "out"
    args = argparse.Namespace(
        videos=str(media),
        out=str(out),
        labellers="embedded,ollama:qwen3:8b",
        asr_model="tiny.en",
        no_clips=False,
        overrides=[f"ollama_host={fake_ollama.host}"],
    )
    assert _build(args) == 0
    with (out / "sentences.tsv").open() as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    assert len(rows) >= 2 and all((out / r["clip"]).stat().st_size > 1000 for r in rows)
    assert all(float(r["t1"]) > float(r["t0"]) for r in rows) and "country" in " ".join(r["text"] for r in rows)
    with (out / "disagreements.tsv").open() as f:
        disputed = list(csv.DictReader(f, delimiter="\t"))
    assert len(disputed) == sum(r["embedded"] != r["ollama:qwen3:8b"] for r in rows) >= 1
    with pytest.raises(UsageError, match="still need a human label"):
        _resolve(argparse.Namespace(dir=str(out)))
    with (out / "disagreements.tsv").open("w") as f:  # the human says NEITHER to everything disputed
        f.write("id\ttext\tembedded\tollama:qwen3:8b\thuman\n")
        for r in disputed:
            f.write(f"{r['id']}\t{r['text']}\t{r['embedded']}\t{r['ollama:qwen3:8b']}\tNEITHER\n")
    assert _resolve(argparse.Namespace(dir=str(out))) == 0
    rep = json.loads((out / "report.json").read_text())
    assert rep["sentences"] == len(rows) and rep["agreement_with_human_on_disputed"]["ollama:qwen3:8b"] == 0.0
