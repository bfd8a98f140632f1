"""kill -9 of sgen mid-run, with a real arbiter downstream: the sentences said before,
during and after its restart each end in exactly one outcome and play once."""

from __future__ import annotations

import signal
import subprocess
import time

import numpy as np
import pytest

from common import keys
from common.bus import Bus, TransportConfig
from common.messages import Label, Outcome, SpeechAct, Utterance
from common.presence import alive_services
from tests import restart_rig as rig
from tests.conftest import Collector, free_port

T0 = 1_700_000_000.0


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
            procs["motion"] = rig.start("motion", ep, tmp_path / "motion.log", rig.motion_sets(tmp_path))
            procs["sgen"] = rig.start("sgen", ep, tmp_path / "sgen1.log")
            assert rig.wait(lambda: {"motion", "sgen"} <= set(alive_services(bus, 0.5).get("pepper1", {})), 60)
            said = [_say(bus, i) for i in range(3)]
            assert rig.wait(lambda: "s0" in {o.utterance_id for o in outcomes.items}, 30)
            procs["sgen"].send_signal(signal.SIGKILL)
            procs["sgen"].wait(10)
            said += [_say(bus, i) for i in range(3, 5)]  # said while sgen is down
            time.sleep(1.0)
            procs["sgen"] = rig.start("sgen", ep, tmp_path / "sgen2.log")
            said += [_say(bus, 5)]
            assert rig.wait(lambda: set(said) <= {o.utterance_id for o in outcomes.items}, 90)
            time.sleep(1.5)  # a second outcome for any of them would come by now
            got = [(o.utterance_id, o.status, o.reason) for o in outcomes.items]
    finally:
        rig.stop(procs.values())
    assert sorted(u for u, _, _ in got) == sorted(said), got  # exactly one outcome each
    assert all(status == "executed" for _, status, _ in got), got
    log = (tmp_path / "motion.log").read_text(errors="replace")
    assert all(log.count(f"start {u} (") == 1 for u in said)  # each played once
