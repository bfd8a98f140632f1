"""The encoders a classifier is fine-tuned from: names, and all-mpnet-base-v2 unpacked
from its split zip (here a small zip split the same way)."""

from __future__ import annotations

import io
import zipfile

import pytest

from services.gsd import encoders
from services.gsd.encoders import MPNET_DIR, EncoderError


def split_zip(tmp_path, members: dict[str, bytes], pieces: int = 3) -> list:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for name, data in members.items():
            z.writestr(name, data)
    raw = buf.getvalue()
    step = len(raw) // pieces + 1
    out = []
    for i in range(pieces):
        part = tmp_path / f"m.zip.{i + 1:03d}"
        part.write_bytes(raw[i * step : (i + 1) * step])
        out.append(part)
    return out


def test_encoders_are_chosen_by_name_and_an_unknown_one_is_a_one_line_error():
    assert encoders.get("minilm-l6").type_ids and not encoders.get("mpnet-base").type_ids
    assert encoders.get("mpnet-base").cls == "<s>"
    with pytest.raises(EncoderError, match="accepted: minilm-l6, mpnet-base"):
        encoders.get("bert-huge")


def test_mpnet_is_unpacked_once_from_its_pieces_and_keeps_only_the_model_folder(tmp_path):
    parts = split_zip(
        tmp_path,
        {
            f"{MPNET_DIR}/model.safetensors": b"w" * 5000,
            f"{MPNET_DIR}/tokenizer.json": b"{}",
            f"{MPNET_DIR}/desktop.ini": b"x",
            f"{MPNET_DIR}/1_Pooling/config.json": b"{}",
        },
    )
    with pytest.raises(EncoderError, match="setup-encoder"):
        encoders.get("mpnet-base").folder(tmp_path / "models")
    target = encoders.unpack(parts, tmp_path / "models")
    assert sorted(p.name for p in target.iterdir()) == ["model.safetensors", "tokenizer.json"]
    assert (target / "model.safetensors").read_bytes() == b"w" * 5000
    assert encoders.get("mpnet-base").folder(tmp_path / "models") == target
    parts[0].write_bytes(b"not a zip")  # unpacked already: the pieces are not read again
    assert encoders.unpack(parts, tmp_path / "models") == target


def test_broken_pieces_are_a_one_line_error_and_leave_nothing_behind(tmp_path):
    parts = split_zip(tmp_path, {f"{MPNET_DIR}/model.safetensors": b"w" * 5000})
    with pytest.raises(EncoderError, match="do not make a zip"):
        encoders.unpack(parts[1:], tmp_path / "models")
    other = split_zip(tmp_path, {"elsewhere/model.safetensors": b"w"}, pieces=1)
    with pytest.raises(EncoderError, match="has no"):
        encoders.unpack(other, tmp_path / "models")
    assert not list((tmp_path / "models").iterdir())
