"""The link cut of issue 8, end to end: a robot host running the real motion arbiter
(record backend, watching the GPU PC's gsd and sgen as deploy/hosts/robot.toml says),
the GPU PC running the real gsd and sgen for every robot, and the site router between
them, each in its own network namespace with the deployed lease and reconnect period.

``CutRig.measure(cut_s)`` plays a gesture, cuts the robot host's link mid-gesture for
``cut_s``, and returns when (seconds after the cut) the arbiter dropped the gesture,
sent the first command of its safe move, and its MotionState showed the safe pose;
then when (seconds after the link's return) the GPU PC's services were back in the
robot host's view and a new sentence's gesture started. Used by
tests/deploy/test_cut.py (once, 30 s) and benchmarks/net_cut.py (repeated).
"""

from __future__ import annotations

import json
import subprocess
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from common import keys
from common.joints import INDEX, LOWER, SAFE_POSE, UPPER
from common.messages import Label, SpeechAct, Trajectory
from services.motion.config import Settings as MotionSettings
from services.motion.engine import Engine
from tests.deploy.harness import Agent, SecureLan, deployed, deployed_link
from tests.deploy.netns import Lan

ACL = {
    "robot-pepper1": {"role": "robot", "robots": ["pepper1"]},
    "robot-pepper2": {"role": "robot", "robots": ["pepper2"]},
    "gpu-pc": {"role": "gpu", "robots": ["*"]},
}
_margin = MotionSettings().margin
#: where the arbiter takes the arm: the safe pose inside its margins
SAFE = np.clip(SAFE_POSE, LOWER + _margin, UPPER - _margin)
SAFE_TOL = 0.01  #: rad, every joint
#: both arms held out in front, elbows bent: a typical mimic pose, 1.4 rad from the safe pose
FORWARD = SAFE.copy()
FORWARD[[INDEX["LShoulderPitch"], INDEX["RShoulderPitch"]]] = 0.2
FORWARD[INDEX["LElbowRoll"]], FORWARD[INDEX["RElbowRoll"]] = -0.4, 0.4
#: our own sentences (the cut lands in the first one's gesture)
CUT_SENTENCE = "Please hold both of your arms out in front of you for a moment."
RESUME_SENTENCES = (
    "Thank you, that was very helpful.",
    "We can talk about the results next time.",
    "The nurse will bring you some water.",
)
GESTURE_S, CUT_AFTER_S = 8.0, 2.0


def distance(pose) -> float:
    return float(np.max(np.abs(np.asarray(pose) - SAFE)))


def safe_move(traj: Trajectory, lost_at: float, settings: MotionSettings | None = None) -> dict[str, float] | None:
    """The arbiter's move to the safe pose alone, without a network: the real Engine
    plays ``traj`` on a simulated 50 Hz clock and loses a watched service ``lost_at``
    seconds in. {reached_s: loss -> every joint within SAFE_TOL, distance_rad: how far
    the arm was at the loss, overshoot_rad: the farthest it went after reaching}, or
    None if the gesture was not playing then."""
    cfg = (settings or MotionSettings(auto_activate=True)).engine_config("pepper1")
    e = Engine(cfg, active=True)
    label = SpeechAct.NEITHER if traj.source == "sgen" else SpeechAct.INSTRUCTION
    traj = traj.model_copy(update={"utterance_id": "u1", "robot": "pepper1"})
    now = 0.0
    e.on_trajectory(traj, now)
    e.on_label(
        Label(
            robot="pepper1",
            utterance_id="u1",
            label=label,
            confidence=1.0,
            backend="sim",
            latency_ms=0.0,
            t0=0.0,
            t1=float(traj.times[-1]),
        ),
        now,
    )
    while now < lost_at:
        e.tick(now)
        now += cfg.dt
    if e.executing != "u1":
        return None
    d0, t_lost, reached, over = distance(e.pose), now, None, 0.0
    e.on_upstream(["gsd"], now)
    while now < t_lost + 3.0:
        e.tick(now)
        d = distance(e.pose)
        if reached is None and d < SAFE_TOL:
            reached = now - t_lost
        elif reached is not None:
            over = max(over, d)
        now += cfg.dt
    if reached is None:
        return {"reached_s": float("inf"), "distance_rad": d0, "overshoot_rad": float("nan")}
    return {"reached_s": reached, "distance_rad": d0, "overshoot_rad": over}


def hold_pose(pose, seconds: float = 6.0) -> Trajectory:
    q = np.asarray(pose, float)
    return Trajectory(
        robot="pepper1", utterance_id="p", source="mimic", times=np.array([0.0, seconds]), angles=np.stack([q, q])
    )


class CutRig:
    """Hosts robot (pepper1) and gpu, optionally robot2 (pepper2), with their services."""

    def __init__(self, lan: Lan, certs: Path, folder: Path, second_robot: bool = False):
        self.lan, self.folder = lan, folder
        self.link = deployed_link()
        self.net = SecureLan(lan, certs, folder, ACL, **self.link)
        self.second_robot = second_robot
        self.logs = folder / "logs"
        self.logs.mkdir(exist_ok=True)
        self.procs: dict[str, subprocess.Popen] = {}
        self.records: dict[str, Path] = {}
        self.watch: dict[str, Agent] = {}
        self._i = 0

    # -- set-up -------------------------------------------------------------------
    def start(self, timeout: float = 180.0) -> CutRig:
        robots = [("robot", "robot-pepper1", "pepper1")] + (
            [("robot2", "robot-pepper2", "pepper2")] if self.second_robot else []
        )
        for name, _, _ in [*robots, ("gpu", "", "")]:
            self.lan.add_host(name)
        net = self.net
        net.start_router()
        gpu = deployed("gpu")
        net.start_host("gpu", "gpu-pc", robot="*", services={"gsd": gpu["gsd"], "sgen": gpu["sgen"]})
        motion = dict(deployed("robot")["motion"])
        self.watched = motion["watch_services"]
        for name, cert, robot in robots:
            net.start_host(name, cert, robot=robot, services={"motion": motion})
        self.procs["gsd"] = net.service("gpu", "gsd", self.logs)
        self.procs["sgen"] = net.service("gpu", "sgen", self.logs)
        for name, _, robot in robots:
            w = self.watch[robot] = net.agent(name)
            w.send("presence", services=self.watched)
            for stream in (keys.MOTION_STATE, keys.MOTION_OUTCOME, keys.LABEL, keys.SGEN_TRAJECTORY):
                w.send("sub", stream=stream)
        deadline = time.monotonic() + timeout
        for robot, w in self.watch.items():  # the GPU PC's services are up and seen from each robot host
            assert w.wait(lambda evs: set(self.watched) <= self._up(evs), max(1.0, deadline - time.monotonic())), (
                f"{robot} does not see {self.watched}; logs in {self.logs}"
            )
        for name, _, robot in robots:
            self.records[robot] = self.folder / f"motion-{robot}.jsonl"
            # the deployed [motion] table, with the record backend for the real Pepper and
            # MotionState at 50 Hz so the test sees each control period
            self.procs[f"motion-{robot}"] = net.service(
                name,
                "motion",
                self.logs,
                "--set",
                "backend=record",
                "--set",
                "auto_activate=true",
                "--set",
                f"record_path={self.records[robot]}",
                "--set",
                "state_hz=50",
            )
        for robot, w in self.watch.items():

            def has_states(evs: list[dict], r: str = robot) -> list[dict]:
                return self.states(r)

            assert w.wait(has_states, max(1.0, deadline - time.monotonic())), (
                f"no motion state from {robot}; logs in {self.logs}"
            )
        return self

    def close(self) -> None:
        self.net.stop_agents()
        for p in self.procs.values():
            self.lan.stop(p)

    def check_alive(self) -> None:
        dead = [n for n, p in self.procs.items() if p.poll() is not None]
        assert not dead, f"{dead} died; logs in {self.logs}"

    # -- what the robot host saw ----------------------------------------------------
    @staticmethod
    def _up(evs: list[dict], since: float = 0.0) -> set[str]:
        state: dict[str, bool] = {}
        for e in evs:
            if e["ev"] == "presence" and e["t"] >= since:
                state[e["service"]] = e["up"]
        return {s for s, up in state.items() if up}

    def states(self, robot: str = "pepper1", since: float = 0.0) -> list[dict]:
        return [
            e
            for e in self.watch[robot].events
            if e["ev"] == "recv" and e["stream"] == keys.MOTION_STATE and e["stamp"] >= since
        ]

    def outcomes(self, robot: str = "pepper1") -> dict[str, dict]:
        return {
            e["id"]: e for e in self.watch[robot].events if e["ev"] == "recv" and e["stream"] == keys.MOTION_OUTCOME
        }

    def commands(self, robot: str = "pepper1") -> list[tuple[float, list[float]]]:
        """(wall time, angles) of every command the arbiter sent to its backend."""
        out = []
        for line in self.records[robot].read_text().splitlines():
            d = json.loads(line)
            if "angles" in d:
                out.append((d["t"], d["angles"]))
        return out

    def say(self, text: str, seconds: float, pose=FORWARD, robot: str = "pepper1") -> str:
        self._i += 1
        w = self.watch[robot]
        ev = w.ask(
            "say",
            "said",
            i=self._i,
            text=text,
            seconds=seconds,
            pose=None if pose is None else [float(a) for a in pose],
        )
        assert ev, f"the agent did not say it: {w.tail()}"
        return ev["id"]

    def wait_idle(self, robot: str = "pepper1", timeout: float = 60.0) -> None:
        """Until the arbiter plays nothing and nothing is queued."""
        w = self.watch[robot]
        assert w.wait(lambda evs: (s := self.states(robot)) and s[-1]["executing"] is None, timeout), (
            f"{robot} still busy; logs in {self.logs}"
        )

    # -- the measurement -------------------------------------------------------------
    def outages(self, robot: str, since: float = 0.0) -> list[float]:
        """Wall times at which ``robot``'s arbiter counted a new upstream outage (its
        MotionState's ``upstream_lost`` went up), from ``since``."""
        out, last = [], None
        for s in self.states(robot):
            if last is not None and s["upstream_lost"] > last and s["stamp"] >= since:
                out.append(s["stamp"])
            last = s["upstream_lost"]
        return out

    def lost_lines(self) -> str:
        """The services' log lines that say a link or a service was lost (for a failure message)."""
        lines = [
            f"{f.name}: {line}"
            for f in sorted(self.logs.glob("*.log"))
            for line in f.read_text(errors="replace").splitlines()
            if " lost" in line
        ]
        return "\n".join(lines[-20:])

    def measure(self, cut_s: float, during_cut: Callable[[], Any] | None = None) -> dict[str, Any]:
        """One cut of the robot host's link mid-gesture; times in seconds (see module doc).
        ``during_cut()``, if given, runs once the safe pose is reached, while the link is
        still down; what it returns is under "during_cut"."""
        w = self.watch["pepper1"]
        self.wait_idle()
        uid = self.say(CUT_SENTENCE, GESTURE_S)
        start = w.wait(lambda evs: next((e for e in self.states() if e["executing"] == uid), None), 60)
        assert start, f"{uid} did not start; logs in {self.logs}"
        # the fault lands mid-gesture: once the arbiter has played CUT_AFTER_S of it
        assert w.wait(lambda evs: self.states(since=start["stamp"] + CUT_AFTER_S), 30)
        at_cut = self.states()[-1]
        lost_before = at_cut["upstream_lost"]
        t_cut = time.time()  # measured from before the link goes down: conservative
        self.lan.cut("robot")
        cut_call = time.time() - t_cut

        def dropped(evs):
            o = self.outcomes().get(uid)
            return o if o and o["status"] == "dropped" else None

        drop = w.wait(dropped, 10)
        assert drop, f"the gesture was not dropped after the cut: {self.outcomes().get(uid)}"
        safe = w.wait(
            lambda evs: next((s for s in self.states(since=drop["stamp"]) if distance(s["pose"]) < SAFE_TOL), None), 10
        )
        assert safe, f"the safe pose was not reached: {self.states()[-1]['pose']}"
        first_safe_cmd = next(t for t, _ in self.commands() if t > drop["stamp"])
        during = during_cut() if during_cut is not None else None
        time.sleep(max(0.0, cut_s - (time.time() - t_cut)))  # the fault under test: the link stays down cut_s
        t_restore = time.time()
        self.lan.restore("robot")
        t_back = time.time()  # both ends up: the link is back

        # back: the robot host sees the GPU PC's services again, and the next sentence plays
        said: list[str] = []
        resumed = None
        while resumed is None and time.time() - t_back < 15.0:
            self.check_alive()
            said.append(self.say(RESUME_SENTENCES[len(said) % len(RESUME_SENTENCES)], 1.5))
            resumed = w.wait(
                lambda evs: next((s for s in self.states(since=t_back) if s["executing"] in said), None), 0.3
            )  # a sentence every 0.3 s until one plays
        assert resumed, f"no gesture after the return; logs in {self.logs}"
        back = w.wait(
            lambda evs: (
                set(self.watched) <= self._up(evs, since=t_back)
                and [e for e in evs if e["ev"] == "presence" and e["up"] and e["t"] >= t_back]
            ),
            10,
        )
        assert back, "the robot host did not see the GPU PC's services come back"
        t_seen = max(e["t"] for e in w.events if e["ev"] == "presence" and e["up"] and e["t"] >= t_back)
        # every sentence said after the return ends, executed or dropped with a reason
        assert w.wait(lambda evs: set(said) <= set(self.outcomes()), 60), (said, list(self.outcomes()))
        outs = self.outcomes()
        return {
            "t_cut": t_cut,
            "t_restore": t_restore,
            "during_cut": during,
            "cut_s": round(t_back - t_cut, 2),
            # how long the ip commands took (the kernel's lock on links can make them wait)
            "ip_cut_s": round(cut_call, 3),
            "ip_restore_s": round(t_back - t_restore, 3),
            "source": drop["source"],
            "distance_at_cut_rad": round(distance(at_cut["pose"]), 3),
            "drop_reason": drop["reason"],
            "detect_s": round(drop["stamp"] - t_cut, 3),
            "safe_move_start_s": round(first_safe_cmd - t_cut, 3),
            "safe_reached_s": round(safe["stamp"] - t_cut, 3),
            "upstream_lost_counted": self.states()[-1]["upstream_lost"] - lost_before,
            "services_back_s": round(t_seen - t_back, 3),
            "resumed_s": round(resumed["stamp"] - t_back, 3),
            "resumed_with": resumed["executing"],
            "after_return": {u: (outs[u]["status"], outs[u]["source"], outs[u]["reason"]) for u in said},
        }


@contextmanager
def running_rig(**kw: Any) -> Iterator[CutRig]:
    """A started rig in a fresh folder with its own certificates, closed on exit (benchmarks)."""
    from tests.deploy.conftest import make_certs

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        certs = make_certs(folder / "certs", "router:10.77.1.1,10.77.2.1", "robot-pepper1", "gpu-pc")
        with Lan() as lan:
            rig = CutRig(lan, certs, folder, **kw)
            try:
                yield rig.start()
            finally:
                rig.close()
