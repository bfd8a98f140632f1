"""kill -9 of mimic mid-run, with the camera streaming and a real arbiter downstream:
every CONSENT / INSTRUCTION label said before, during and after its restart ends in
exactly one outcome and no gesture plays twice, though the restarted mimic answers
again each label the bus's history still holds, from an empty frame buffer (back after
1 s; after 25 s, when the gestures of the labels said meanwhile come too late)."""

from __future__ import annotations

import signal
import subprocess
import threading
import time
from collections import Counter

import pytest

from common import keys
from common.bus import Bus, TransportConfig
from common.codec import decode
from common.messages import CameraFrame, Label, MotionState, Outcome, ServiceState, SpeechAct, Trajectory
from common.presence import alive_services
from tests import restart_rig as rig
from tests.conftest import Collector, free_port

FPS = 15.0


class Camera:
    """The robot's camera: the clip in a loop at FPS, stamped with the wall clock."""

    def __init__(self, bus: Bus, frames: list) -> None:
        self.bus, self.frames, self.stop = bus, frames, threading.Event()
        self.thread = threading.Thread(target=self._run, name="camera", daemon=True)

    def _run(self) -> None:
        seq, t_next = 0, time.monotonic()
        while not self.stop.is_set():
            img = self.frames[seq % len(self.frames)]
            self.bus.publish(keys.CAMERA, CameraFrame(robot="pepper1", seq=seq, t=time.time(), image=img))
            seq += 1
            t_next += 1 / FPS
            self.stop.wait(max(0.0, t_next - time.monotonic()))

    def __enter__(self) -> Camera:
        self.thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stop.set()
        self.thread.join(5)


def _say(bus: Bus, i: int, ahead_s: float = -0.4) -> str:
    """The label gsd gives a 1.6 s sentence that ends ``ahead_s`` from now (just after
    it ended; ahead_s > 0: mimic waits for the frames up to its end)."""
    uid = f"m{i}"
    t1 = time.time() + ahead_s
    act = SpeechAct.CONSENT if i % 2 == 0 else SpeechAct.INSTRUCTION
    bus.publish(
        keys.LABEL,
        Label(
            robot="pepper1",
            utterance_id=uid,
            label=act,
            confidence=1,
            backend="test",
            latency_ms=1,
            t0=t1 - 1.6,
            t1=t1,
            utterance_stamp=time.time(),
        ),
    )
    return uid


def _ids(items) -> set[str]:
    return {m.utterance_id for m in items}


@pytest.mark.slow
@pytest.mark.parametrize("down_s", [1.0, 25.0])
def test_kill_9_of_mimic_mid_run_gives_each_label_one_outcome_and_no_replay(tmp_path, down_s, raise_frames):
    ep = f"tcp/127.0.0.1:{free_port()}"
    procs: dict[str, subprocess.Popen] = {}
    try:
        with Bus(TransportConfig(mode="router", listen=[ep]), "test") as bus, Camera(bus, raise_frames[20:110]):
            outcomes, trajs, sent, states = Collector(), Collector(), Collector(), Collector()
            mimic_states: list[ServiceState] = []
            bus.subscribe(keys.MOTION_OUTCOME, Outcome, outcomes)
            bus.subscribe(keys.MIMIC_TRAJECTORY, Trajectory, trajs)
            bus.subscribe(keys.MOTION_SENT, Trajectory, sent)
            bus.subscribe(keys.MOTION_STATE, MotionState, states)
            bus.subscribe_raw(
                keys.state_key("pepper1", "mimic"),
                lambda s: mimic_states.append(decode(s.payload.to_bytes(), ServiceState)),
            )

            def seeing(since: int) -> bool:  # a mimic (started after state #since) sees the person
                return any(s.info.get("frames_with_person", 0) > 0 for s in mimic_states[since:])

            procs["motion"] = rig.start("motion", ep, tmp_path / "motion.log", rig.motion_sets(tmp_path, "state_hz=10"))
            procs["mimic"] = rig.start("mimic", ep, tmp_path / "mimic1.log", ["keyframe_every=5"])
            up = {"motion", "mimic"}
            assert rig.wait(lambda: up <= set(alive_services(bus, 0.5).get("pepper1", {})), 60), rig.tails(tmp_path)
            assert rig.wait(lambda: seeing(0), 60), (mimic_states[-1:], rig.tails(tmp_path))
            said = [_say(bus, 0)]
            assert rig.wait(lambda: "m0" in _ids(outcomes.items), 30), (trajs.items, rig.tails(tmp_path))
            said += [_say(bus, 1), _say(bus, 2, ahead_s=1.0)]  # mimic waits for m2's last frames...
            assert rig.wait(lambda: "m1" in _ids(trajs.items), 30), rig.tails(tmp_path)  # ...when it is killed
            procs["mimic"].send_signal(signal.SIGKILL)
            procs["mimic"].wait(10)
            n_states = len(mimic_states)
            answered_before = _ids(trajs.items)
            said += [_say(bus, 3), _say(bus, 4)]  # said while mimic is down: no frames of them anywhere
            time.sleep(down_s)  # the outage itself, not a wait for a result
            procs["mimic"] = rig.start("mimic", ep, tmp_path / "mimic2.log", ["keyframe_every=5"])
            assert rig.wait(lambda: seeing(n_states), 60), (mimic_states[-1:], rig.tails(tmp_path))
            said += [_say(bus, 5)]
            assert rig.wait(lambda: set(said) <= _ids(outcomes.items), 60), (outcomes.items, rig.tails(tmp_path))

            def answered_again() -> int:
                return len(trajs.items) - len(_ids(trajs.items))

            def late_seen() -> bool:  # the arbiter has taken (and ignored) each trajectory answered again
                last = states.items[-1] if states.items else None
                return last is not None and last.counters.get("late_trajectories", 0) >= answered_again()

            assert rig.wait(late_seen, 30), (states.items[-1:], answered_again())
            said += [_say(bus, 6)]  # and the pipeline still works
            assert rig.wait(lambda: "m6" in _ids(outcomes.items), 30), (outcomes.items, rig.tails(tmp_path))
            time.sleep(1.0)  # margin: nothing more is expected
            got = [(o.utterance_id, o.status, o.reason, o.source) for o in outcomes.items]
            n_trajs = Counter(t.utterance_id for t in trajs.items)
            n_sent = Counter(t.utterance_id for t in sent.items if t.info.get("status") == "executed")
    finally:
        rig.stop(procs.values())
    print({"down_s": down_s, "answered_before_kill": sorted(answered_before), "trajs": dict(n_trajs), "got": got})
    assert sorted(u for u, *_ in got) == sorted(said), got  # exactly one outcome each
    if down_s < 10:  # the restarted mimic answered again what it had answered (the history)
        assert all(n_trajs[u] >= 2 for u in answered_before), n_trajs
    by_uid = {u: (status, reason, source) for u, status, reason, source in got}
    for u in said:
        late = u in ("m3", "m4") or (u == "m2" and u not in answered_before)  # answered only after the restart
        if down_s > 15 and late:  # said at the start of a long outage: too late when answered
            assert by_uid[u][0] == "dropped" and by_uid[u][1].startswith(("stale", "timed out")), (u, by_uid[u])
        else:
            assert by_uid[u][0::2] == ("executed", "mimic"), (u, by_uid[u])
    log = (tmp_path / "motion.log").read_text(errors="replace")
    played = {u: log.count(f"start {u} (") for u in said}
    executed = {u for u, (status, _, _) in by_uid.items() if status == "executed"}
    assert played == {u: int(u in executed) for u in said}, played  # each executed one played once, no other
    assert n_sent == Counter(executed), n_sent
