"""The audio bridge for files (`medgest bridge audio FILE`): blocks, the clock, bad flags."""

from __future__ import annotations

import numpy as np

from apps.bridges.audio import file_blocks, publish_file
from common import keys
from common.messages import AudioChunk
from services.asr.audio import to_int16
from tests.bridges.helpers import medgest

T0 = 1_765_700_000.0


def test_file_blocks_cover_the_file_and_the_tail_silence():
    x = np.linspace(-0.5, 0.5, 2500).astype(np.float32)
    blocks = list(file_blocks(x, chunk_ms=100, tail_silence_s=0.1))
    assert [o for o, _ in blocks] == [0, 1600, 3200]
    pcm = np.concatenate([b for _, b in blocks])
    assert pcm.dtype == np.int16 and len(pcm) == 2500 + 1600
    assert np.all(pcm[2500:] == 0)
    assert np.array_equal(pcm[:2500], to_int16(x))


def test_bridge_publishes_a_file_on_the_given_clock(bus_pair, collector, tmp_path):
    import soundfile as sf

    a, b = bus_pair
    x = 0.2 * np.sin(2 * np.pi * 200 * np.arange(8000 + 300) / 16000)
    sf.write(tmp_path / "x.wav", x, 16000, subtype="PCM_16")
    a.subscribe(keys.AUDIO, AudioChunk, collector)
    r = publish_file(
        b, tmp_path / "x.wav", "pepper1", start_at=T0, realtime=False, chunk_ms=100, tail_silence_s=0.2, wait_s=5
    )
    got = collector.wait_for(r["chunks"], timeout=10)
    assert r["chunks"] == 8 and len(got) == 8
    assert [c.seq for c in got] == list(range(8))
    assert [round(c.t0 - T0, 4) for c in got] == [round(0.1 * i, 4) for i in range(8)]
    assert all(c.sample_rate == 16000 and c.source == "file" and c.samples.dtype == np.int16 for c in got)
    pcm = np.concatenate([c.samples for c in got])
    assert len(pcm) == 8300 + 3200 and np.all(pcm[8300:] == 0)


def test_audio_refuses_bad_flags(tmp_path, capsys):
    assert medgest("audio") == 2
    assert medgest("audio", str(tmp_path / "none.wav")) == 2
    assert "no such file" in capsys.readouterr().out
