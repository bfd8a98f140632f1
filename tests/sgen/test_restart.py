"""kill -9 of sgen mid-run, with a real arbiter downstream: the sentences said before,
during and after its restart each end in exactly one outcome and play once."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from apps.demo.procs import wait_for
from common import keys
from common.bus import Bus, TransportConfig
from common.messages import Label, Outcome, SpeechAct, Utterance
from common.presence import alive_services
from tests.conftest import Collector, free_port

REPO = Path(__file__).resolve().parents[2]
T0 = 1_700_000_000.0


def _start(name: str, ep: str, work: Path, log: Path) -> subprocess.Popen:
    argv = [sys.executable, "-m", f"services.{name}", "--mode", "client", "--connect", ep, "--robot", "pepper1"]
    if name == "motion":
        argv += ["--set", "auto_activate=true", "--set", "backend=record", "--set", f"record_path={work / 'rec.jsonl'}"]
        argv += ["--set", f"journal_dir={work}"]
    with log.open("wb") as fh:
        return subprocess.Popen(argv, stdout=fh, stderr=subprocess.STDOUT, cwd=REPO, env=dict(os.environ))


def _wait(pred, timeout: float) -> bool:
    return wait_for(pred, timeout, step=0.05)


def _say(bus: Bus, i: int) -> str:
    uid = f"s{i}"
    t0 = T0 + 10 * i
    rng = np.random.default_rng(i)
    audio = (np.sin(np.arange(24000) / 16000 * 2 * np.pi * 180) * 8000 * rng.uniform(0.5, 1, 24000)).astype(np.int16)
    bus.publish(
        keys.UTTERANCE,
        Utterance(
            robot="pepper1", utterance_id=uid, seq=i, text="A sentence.", t0=t0, t1=t0 + 1.5, confidence=1, audio=audio
        ),
    )
    bus.publish(
        keys.LABEL,
        Label(
            robot="pepper1",
            utterance_id=uid,
            label=SpeechAct.NEITHER,
            confidence=1,
            backend="test",
            latency_ms=1,
            t0=t0,
            t1=t0 + 1.5,
        ),
    )
    return uid


@pytest.mark.slow
def test_kill_9_of_sgen_mid_run_gives_each_sentence_one_outcome_and_one_play(tmp_path):
    ep = f"tcp/127.0.0.1:{free_port()}"
    procs: dict[str, subprocess.Popen] = {}
    try:
        with Bus(TransportConfig(mode="router", listen=[ep]), "test") as bus:  # the hub, with the history
            outcomes = Collector()
            bus.subscribe(keys.MOTION_OUTCOME, Outcome, outcomes)
            procs["motion"] = _start("motion", ep, tmp_path, tmp_path / "motion.log")
            procs["sgen"] = _start("sgen", ep, tmp_path, tmp_path / "sgen1.log")
            assert _wait(lambda: {"motion", "sgen"} <= set(alive_services(bus, 0.5).get("pepper1", {})), 60)
            said = [_say(bus, i) for i in range(3)]
            assert _wait(lambda: "s0" in {o.utterance_id for o in outcomes.items}, 30)
            procs["sgen"].send_signal(signal.SIGKILL)
            procs["sgen"].wait(10)
            said += [_say(bus, i) for i in range(3, 5)]  # said while sgen is down
            time.sleep(1.0)
            procs["sgen"] = _start("sgen", ep, tmp_path, tmp_path / "sgen2.log")
            said += [_say(bus, 5)]
            assert _wait(lambda: set(said) <= {o.utterance_id for o in outcomes.items}, 90)
            time.sleep(1.5)  # a second outcome for any of them would come by now
            got = [(o.utterance_id, o.status, o.reason) for o in outcomes.items]
    finally:
        for p in procs.values():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()
    assert sorted(u for u, _, _ in got) == sorted(said), got  # exactly one outcome each
    assert all(status == "executed" for _, status, _ in got), got
    log = (tmp_path / "motion.log").read_text(errors="replace")
    assert all(log.count(f"start {u} (") == 1 for u in said)  # each played once
