"""The live microphone source (`medgest bridge audio --mic`): sounddevice is optional.

A fake sounddevice module stands in for the sound card (hardware) in sys.modules."""

from __future__ import annotations

import sys
import threading
import types

import numpy as np
import pytest

from apps.bridges.audio import MicUnavailable, check_mic, publish_mic
from common import keys
from common.messages import AudioChunk
from tests.bridges.helpers import medgest
from tests.conftest import wait_matched


class FakeStream:
    def __init__(self, sd: FakeSoundDevice, kw: dict):
        self.sd, self.kw = sd, kw
        self._thread = threading.Thread(target=self._play, daemon=True)

    def _play(self) -> None:  # PortAudio calls back from its own thread
        for block in self.sd.blocks:
            self.kw["callback"](block.reshape(-1, 1), len(block), None, None)

    def __enter__(self):
        self.sd.opened.append(self.kw)
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._thread.join(5)
        self.sd.closed += 1


class FakeSoundDevice(types.ModuleType):
    def __init__(self, blocks=(), fail: Exception | None = None):
        super().__init__("sounddevice")
        self.blocks, self.fail = list(blocks), fail
        self.checked: list[dict] = []
        self.opened: list[dict] = []
        self.closed = 0

    def check_input_settings(self, **kw) -> None:
        self.checked.append(kw)
        if self.fail is not None:
            raise self.fail

    def InputStream(self, **kw) -> FakeStream:  # sounddevice's name
        return FakeStream(self, kw)


def test_microphone_blocks_are_published_as_16k_int16_chunks(bus_pair, collector, monkeypatch):
    a, b = bus_pair
    blocks = [(np.arange(1600) * (k + 1) % 3000).astype(np.int16) for k in range(5)]
    sd = FakeSoundDevice(blocks)
    monkeypatch.setitem(sys.modules, "sounddevice", sd)
    a.subscribe(keys.AUDIO, AudioChunk, collector)
    wait_matched(b, keys.key("pepper1", keys.AUDIO))
    stop, result = threading.Event(), []
    th = threading.Thread(target=lambda: result.append(publish_mic(b, "pepper1", 100, stop)))
    th.start()
    got = collector.wait_for(5)
    stop.set()
    th.join(10)
    assert result == [5] and len(got) == 5
    assert [c.seq for c in got] == [0, 1, 2, 3, 4]
    assert all(c.source == "mic" and c.sample_rate == 16000 and c.samples.dtype == np.int16 for c in got)
    assert all(np.array_equal(c.samples, blk) for c, blk in zip(got, blocks))
    assert all(x.t0 <= y.t0 for x, y in zip(got, got[1:]))
    opened = sd.opened[0]
    assert (opened["samplerate"], opened["channels"], opened["dtype"], opened["blocksize"]) == (16000, 1, "int16", 1600)
    assert sd.checked == [{"device": None, "channels": 1, "samplerate": 16000, "dtype": "int16"}]
    assert sd.closed == 1


def test_without_sounddevice_the_microphone_is_a_one_line_error_and_exit_2(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "sounddevice", None)  # import sounddevice -> ImportError
    with pytest.raises(MicUnavailable, match="sounddevice is not usable") as e:
        check_mic()
    assert "\n" not in str(e.value) and "medgest[mic]" in str(e.value)
    assert medgest("audio", "--mic") == 2
    out = capsys.readouterr().out.strip()
    assert out.startswith("medgest bridge: no microphone support") and "\n" not in out
    assert "Traceback" not in out


def test_a_missing_input_device_is_a_one_line_error(monkeypatch, capsys):
    sd = FakeSoundDevice(fail=ValueError("No input device matching 'usb'\nmore detail"))
    monkeypatch.setitem(sys.modules, "sounddevice", sd)
    assert medgest("audio", "--mic", "--mic-device", "usb") == 2
    out = capsys.readouterr().out.strip()
    assert out == "medgest bridge: no usable microphone 'usb': No input device matching 'usb'"
    assert sd.checked[0]["device"] == "usb" and sd.opened == []
    assert medgest("audio", "talk.wav", "--mic-device", "2") == 2  # a device without --mic
    assert "--mic-device needs --mic" in capsys.readouterr().out
