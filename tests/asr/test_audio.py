"""File decoding, stream resampling, chunk vetting."""

from __future__ import annotations

import numpy as np
import pytest
import soundfile as sf

from services.asr.audio import (
    AudioFileError,
    StreamResampler,
    check_chunk,
    load_file,
    resample,
    to_int16,
)

R = 16000


def test_load_file_resamples_and_mixes_to_mono(tmp_path):
    t = np.arange(44100) / 44100
    stereo = np.stack([0.5 * np.sin(2 * np.pi * 440 * t), 0.5 * np.sin(2 * np.pi * 440 * t)], axis=1)
    sf.write(tmp_path / "a.wav", stereo, 44100)
    x = load_file(tmp_path / "a.wav")
    assert x.dtype == np.float32 and abs(len(x) - R) <= 1
    spectrum = np.abs(np.fft.rfft(x))
    assert abs(np.argmax(spectrum) * R / len(x) - 440) < 3


def test_load_file_reads_mp3_and_a_video_audio_track(tmp_path):
    import subprocess

    import imageio_ffmpeg  # a dependency: its bundled ffmpeg, as no system ffmpeg is installed

    t = np.arange(R) / R
    sf.write(tmp_path / "a.wav", 0.4 * np.sin(2 * np.pi * 500 * t), R)
    subprocess.run(
        [
            imageio_ffmpeg.get_ffmpeg_exe(),
            "-loglevel",
            "error",
            "-y",
            "-i",
            str(tmp_path / "a.wav"),
            str(tmp_path / "a.mp3"),
        ],
        check=True,
    )
    x = load_file(tmp_path / "a.mp3")
    assert 0.9 * R < len(x) < 1.2 * R and np.abs(x).max() > 0.2


@pytest.mark.parametrize(
    "content,match", [(None, "no such file"), (b"", "empty"), (b"RIFF\x00\x00garbage" * 10, "not a readable")]
)
def test_bad_files_raise_one_line_errors(tmp_path, content, match):
    p = tmp_path / "x.wav"
    if content is not None:
        p.write_bytes(content)
    with pytest.raises(AudioFileError, match=match) as e:
        load_file(p)
    assert "\n" not in str(e.value)


def test_video_without_audio_is_an_error(tmp_path):
    video = tmp_path / "v.mp4"
    import imageio.v2 as imageio

    with imageio.get_writer(video, fps=10) as w:
        for _ in range(5):
            w.append_data(np.zeros((32, 32, 3), np.uint8))
    with pytest.raises(AudioFileError, match="no audio track"):
        load_file(video)


def test_stream_resampler_chunked_matches_whole_signal():
    t = np.arange(48000) / 48000
    x = (0.5 * np.sin(2 * np.pi * 300 * t)).astype(np.float32)
    rs = StreamResampler()
    chunks = [rs(x[i : i + 4800], 48000) for i in range(0, len(x), 4800)]
    y = np.concatenate(chunks)
    assert abs(len(y) - R) < 64  # filter delay only
    ref = resample(x, 48000)
    core = slice(200, len(y) - 200)
    # the stateful filter may delay the output by a few samples: best alignment
    err = min(np.abs(y[core] - ref[lag : lag + len(y)][core]).max() for lag in range(0, 40))
    assert err < 0.02
    assert rs(x[:1600], R) is not None and len(rs(x[:1600], R)) == 1600  # 16 kHz passes through


def test_check_chunk_rejects_clipping_only():
    rng = np.random.default_rng(0)
    ok = to_int16(0.3 * rng.standard_normal(1600).clip(-1, 1))
    assert check_chunk(ok) is None
    clipped = to_int16((3 * rng.standard_normal(1600)).clip(-1, 1))
    reason = check_chunk(clipped)
    assert reason is not None and "clipped" in reason
    assert check_chunk(np.full(1600, 0.99999, np.float32)) is not None
    assert check_chunk(np.array([np.nan] * 10, np.float32)) is not None
    one_peak = ok.copy()
    one_peak[5] = 32767
    assert check_chunk(one_peak) is None
