"""kill -9 of the classifier mid-run, with real sgen and a real arbiter downstream: the
sentences said before, during and after its restart each end in exactly one outcome,
and none plays twice, though the restarted gsd labels again every sentence still in
the bus's history (back after 1 s, and after 25 s, when those said meanwhile are stale)."""

from __future__ import annotations

import signal
import subprocess
import time
from collections import Counter

import numpy as np
import pytest

from common import keys
from common.bus import Bus, TransportConfig
from common.messages import Label, MotionState, Outcome, Trajectory, Utterance
from common.presence import alive_services
from tests import restart_rig as rig
from tests.conftest import Collector, free_port

T0 = 1_700_000_000.0
#: what a patient hears between the clinical steps; the assertions hold whatever the
#: classifier answers (a CONSENT or INSTRUCTION would be dropped for want of mimic)
SENTENCES = [
    "Your results came back from the lab yesterday.",
    "We will see each other again in two weeks.",
    "The weather has been lovely this week.",
    "My daughter lives in Leeds.",
    "The clinic opens at nine.",
    "The nurse will bring you a glass of water.",
    "Parking is free for patients after six.",
]
JOIN_TIMEOUT_S = 6.0  #: a label bound for mimic (not running here) ends dropped this soon


def _say(bus: Bus, i: int) -> str:
    """Publish sentence ``i`` as asr would (text and audio); gsd labels it."""
    uid = f"g{i}"
    t0 = T0 + 10 * i
    rng = np.random.default_rng(i)
    audio = (np.sin(np.arange(24000) / 16000 * 2 * np.pi * 180) * 8000 * rng.uniform(0.5, 1, 24000)).astype(np.int16)
    text = SENTENCES[i % len(SENTENCES)]
    bus.publish(
        keys.UTTERANCE,
        Utterance(robot="pepper1", utterance_id=uid, seq=i, text=text, t0=t0, t1=t0 + 1.5, confidence=1, audio=audio),
    )
    return uid


def _ids(items) -> set[str]:
    return {m.utterance_id for m in items}


@pytest.mark.slow
@pytest.mark.parametrize("down_s", [1.0, 25.0])
def test_kill_9_of_gsd_mid_run_gives_each_sentence_one_outcome_and_no_replay(tmp_path, down_s):
    ep = f"tcp/127.0.0.1:{free_port()}"
    procs: dict[str, subprocess.Popen] = {}
    try:
        with Bus(TransportConfig(mode="router", listen=[ep]), "test") as bus:  # the hub, and asr, with the history
            outcomes, labels, sent, states = Collector(), Collector(), Collector(), Collector()
            bus.subscribe(keys.MOTION_OUTCOME, Outcome, outcomes)
            bus.subscribe(keys.LABEL, Label, labels)
            bus.subscribe(keys.MOTION_SENT, Trajectory, sent)
            bus.subscribe(keys.MOTION_STATE, MotionState, states)
            arbiter = rig.motion_sets(tmp_path, f"join_timeout_s={JOIN_TIMEOUT_S}", "state_hz=10")
            procs["motion"] = rig.start("motion", ep, tmp_path / "motion.log", arbiter)
            procs["sgen"] = rig.start("sgen", ep, tmp_path / "sgen.log")
            procs["gsd"] = rig.start("gsd", ep, tmp_path / "gsd1.log")
            up = {"motion", "sgen", "gsd"}
            assert rig.wait(lambda: up <= set(alive_services(bus, 0.5).get("pepper1", {})), 60), rig.tails(tmp_path)
            said = [_say(bus, 0)]
            assert rig.wait(lambda: "g0" in _ids(outcomes.items), 30), (labels.items, rig.tails(tmp_path))
            said += [_say(bus, 1), _say(bus, 2)]
            assert rig.wait(lambda: "g1" in _ids(labels.items), 30), rig.tails(tmp_path)  # g2 may still be with gsd
            procs["gsd"].send_signal(signal.SIGKILL)
            procs["gsd"].wait(10)
            labelled_before = _ids(labels.items)
            said += [_say(bus, 3), _say(bus, 4)]  # said while gsd is down
            time.sleep(down_s)  # the outage itself, not a wait for a result
            procs["gsd"] = rig.start("gsd", ep, tmp_path / "gsd2.log")
            said += [_say(bus, 5)]
            assert rig.wait(lambda: set(said) <= _ids(outcomes.items), 90), (outcomes.items, rig.tails(tmp_path))

            # the restarted gsd labels again what the bus's history holds (g0..g2): wait until the
            # arbiter has seen and ignored each of those labels, so a second outcome would be out
            def relabelled() -> int:
                return len(labels.items) - len(_ids(labels.items))

            assert rig.wait(lambda: relabelled() >= len(labelled_before), 30), (labels.items, rig.tails(tmp_path))

            def dups_seen() -> bool:
                last = states.items[-1] if states.items else None
                return last is not None and last.counters.get("duplicate_labels", 0) >= relabelled()

            assert rig.wait(dups_seen, 30), (states.items[-1:], relabelled())
            said += [_say(bus, 6)]  # and the pipeline still works
            assert rig.wait(lambda: "g6" in _ids(outcomes.items), 30), (outcomes.items, rig.tails(tmp_path))
            time.sleep(1.0)  # margin: nothing more is expected
            got = [(o.utterance_id, o.status, o.reason, o.source) for o in outcomes.items]
            first_label: dict[str, str] = {}
            for m in labels.items:
                first_label.setdefault(m.utterance_id, m.label.value)
            n_sent = Counter(t.utterance_id for t in sent.items if t.info.get("status") == "executed")
            n_labels = Counter(m.utterance_id for m in labels.items)
    finally:
        rig.stop(procs.values())
    print({"down_s": down_s, "labelled_before_kill": sorted(labelled_before), "labels": dict(n_labels), "got": got})
    assert sorted(u for u, *_ in got) == sorted(said), got  # exactly one outcome each
    assert all(n_labels[u] >= 2 for u in labelled_before), n_labels  # the history was labelled again
    by_uid = {u: (status, reason, source) for u, status, reason, source in got}
    for u in said:
        status, reason, source = by_uid[u]
        if first_label[u] in ("CONSENT", "INSTRUCTION"):  # no mimic here: dropped after the join timeout
            assert (status, source) == ("dropped", "mimic") and reason.startswith("timed out"), (u, by_uid[u])
        elif down_s > 15 and u in ("g3", "g4"):  # said at the start of a long outage: too late when labelled
            assert (status, source) == ("dropped", "sgen") and reason.startswith("stale"), (u, by_uid[u])
        else:
            assert (status, source) == ("executed", "sgen"), (u, by_uid[u])
    log = (tmp_path / "motion.log").read_text(errors="replace")
    played = {u: log.count(f"start {u} (") for u in said}
    executed = {u for u, (status, _, _) in by_uid.items() if status == "executed"}
    assert played == {u: int(u in executed) for u in said}, played  # each executed one played once, no other
    assert n_sent == Counter(executed), n_sent
