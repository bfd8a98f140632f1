"""``python -m services.sgen`` as a real process: serves one sentence, stops on SIGTERM."""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import pytest

from common import keys
from common.bus import Bus, TransportConfig
from common.messages import Label, SpeechAct, Trajectory, Utterance
from tests.conftest import Collector, wait_matched

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_service_process(endpoint, speech):
    text, x, sr = speech[5]
    got = Collector()
    with Bus(TransportConfig(listen=[endpoint]), "test") as bus:
        bus.subscribe(keys.SGEN_TRAJECTORY, Trajectory, got)
        proc = subprocess.Popen(
            [sys.executable, "-m", "services.sgen", "--connect", endpoint],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        try:
            wait_matched(bus, keys.key("pepper1", keys.LABEL), timeout=30)
            wait_matched(bus, keys.key("pepper1", keys.UTTERANCE), timeout=30)
            t0 = 5000.0
            bus.publish(
                keys.UTTERANCE,
                Utterance(
                    robot="pepper1",
                    utterance_id="p1",
                    seq=0,
                    text=text,
                    t0=t0,
                    t1=t0 + len(x) / sr,
                    confidence=0.9,
                    sample_rate=sr,
                    audio=x,
                ),
            )
            bus.publish(
                keys.LABEL,
                Label(
                    robot="pepper1",
                    utterance_id="p1",
                    label=SpeechAct.NEITHER,
                    confidence=0.9,
                    backend="test",
                    latency_ms=1.0,
                    t0=t0,
                    t1=t0 + len(x) / sr,
                ),
            )
            items = got.wait_for(1, timeout=30)
            assert len(items) == 1 and items[0].utterance_id == "p1" and items[0].source == "sgen"
        finally:
            proc.send_signal(signal.SIGTERM)
            out, _ = proc.communicate(timeout=20)
        assert proc.returncode == 0, out[-2000:]
        assert "gesture for p1" in out
