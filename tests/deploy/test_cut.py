"""Issue 8's fault targets end to end, across real hosts in network namespaces: the
real arbiter on each robot host, the real gsd and sgen on one GPU PC serving two
robots, the site router with TLS and access control, the deployed lease and
reconnect period (tests/deploy/cutrig.py)."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from common import keys
from tests.deploy.cutrig import CutRig
from tests.deploy.netns import Lan, unavailable

_why = unavailable()
pytestmark = [
    pytest.mark.netns,
    pytest.mark.slow,
    pytest.mark.skipif(_why is not None, reason=f"no network namespaces: {_why}"),
]


@pytest.fixture(scope="module")
def rig(certs: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[CutRig]:
    with Lan() as lan:
        r = CutRig(lan, certs, tmp_path_factory.mktemp("cut"), second_robot=True)
        try:
            yield r.start()
        finally:
            r.close()


#: drops that are the arbiter being safe, not a fault of what a test checks: on the 2-core CI machine
#: a starved process can miss its 0.5 s lease for a moment (an upstream blip) or stall the control loop
_SAFETY_DROPS = ("upstream lost", "backend fault")


def _ended(rig, robot: str, uid: str, lost: int) -> bool:
    """Waits until ``uid`` has ended on ``robot``, or until its arbiter counted an outage
    after it was said (then a label or gesture may have been lost in the lapse, and the
    sentence may never end). Whether such a blip, or a safety drop, spoilt it."""

    def ended_or_lapsed(evs):
        return uid in rig.outcomes(robot) or rig.states(robot)[-1]["upstream_lost"] > lost

    assert rig.watch[robot].wait(ended_or_lapsed, 60), f"{uid} did not end; logs in {rig.logs}"
    out = rig.outcomes(robot).get(uid)
    return out is None or (out["status"] == "dropped" and str(out.get("reason", "")).startswith(_SAFETY_DROPS))


def _say_both(rig) -> tuple[list[tuple[str, str]], bool]:
    """One sentence from each robot at once, until both have ended: (said, blipped)."""
    rig.wait_idle("pepper1")
    rig.wait_idle("pepper2")
    for robot in ("pepper1", "pepper2"):  # the GPU PC's services are seen from both robot hosts
        assert rig.watch[robot].wait(lambda evs: set(rig.watched) <= rig._up(evs), 30), f"logs in {rig.logs}"
    lost = {r: rig.states(r)[-1]["upstream_lost"] for r in ("pepper1", "pepper2")}
    said = [
        ("pepper1", rig.say("We will talk about your blood test results today.", 1.5, robot="pepper1")),
        ("pepper2", rig.say("The nurse will come by in a few minutes.", 1.5, robot="pepper2")),
    ]
    blipped = [_ended(rig, robot, uid, lost[robot]) for robot, uid in said]
    return said, any(blipped)


#: how often a check that a starved process's blip spoilt is made again; a fault of what it
#: checks fails every time, a blip (CI once saw three in a minute) seldom twice in a row
_TRIES = 4


def test_one_gpu_pc_serves_two_robots_each_on_its_own_keys(rig):
    """pepper1 and pepper2 speak at once; the one gsd and the one sgen answer each on
    its own keys, each robot host's arbiter plays its own sentence, and neither robot
    host hears the other's labels or gestures."""
    for _ in range(_TRIES):  # an outage or a safety drop is not a routing fault: say both again
        said, blipped = _say_both(rig)
        if not blipped:
            break
    assert not blipped, f"every try lapsed; the services' losses:\n{rig.lost_lines()}"
    for robot, uid in said:
        w = rig.watch[robot]
        out = rig.outcomes(robot)[uid]
        assert out["status"] == "executed", out
        heard = [e for e in w.events if e["ev"] == "recv" and e["stream"] in (keys.LABEL, keys.SGEN_TRAJECTORY)]
        assert uid in {e["id"] for e in heard if e["stream"] == keys.LABEL}
        assert {e["robot"] for e in heard} == {robot}, heard  # only its own robot's, from the shared GPU PC
        labels = [e for e in heard if e["stream"] == keys.LABEL and e["id"] == uid]
        assert labels[0]["backend"]  # decided by the GPU PC's classifier
    # a robot host may not read another robot's stream, even when it asks
    spy = rig.watch["pepper2"]
    spy.send("sub", stream=keys.LABEL, robot="pepper1")
    u3 = rig.say("Your next appointment is on Thursday.", 1.0, robot="pepper1")
    assert rig.watch["pepper1"].wait(lambda evs: u3 in rig.outcomes("pepper1"), 60)
    assert not [e for e in spy.events if e["ev"] == "recv" and e.get("robot") == "pepper1"]


def _pepper2_speaks(rig) -> tuple[str, str]:
    """pepper2 says a sentence while pepper1's link is down: (id, how it ended); said
    again after a blip of pepper2's own."""
    for _ in range(_TRIES):
        rig.wait_idle("pepper2")
        lost = rig.states("pepper2")[-1]["upstream_lost"]
        uid = rig.say("Please take a seat while we wait for the doctor.", 1.5, robot="pepper2")
        if not _ended(rig, "pepper2", uid, lost):
            break
    return uid, rig.outcomes("pepper2").get(uid, {}).get("status", "lapsed")


#: when a cut of pepper1's link could disturb pepper2: as the site router declares the link
#: dead (one lease) and as pepper1's host reconnects and declares everything again, s
_NEAR_CUT_S, _NEAR_RESTORE_S = 1.5, 2.0


def test_thirty_second_cut_safe_pose_within_a_second_and_back_within_two(rig):
    """The robot host's link goes down 30 s while the arm is held out mid-gesture:
    the arbiter drops the gesture and starts the safe move within 1 s of the cut
    (one lease), its MotionState shows the safe pose shortly after, and within 2 s of
    the link's return the GPU PC is back and a new sentence's gesture plays. The other
    robot, whose link stays up, loses nothing: it speaks and gestures during the cut,
    and its arbiter counts no outage when the cut starts or ends."""
    for _ in range(2):  # an outage of pepper2 near the cut or the return: once more, it may be a blip
        since = time.time()
        m = rig.measure(30.0, during_cut=lambda: _pepper2_speaks(rig))
        print(m)

        def near(robot, m=m, since=since):
            return [
                t
                for t in rig.outages(robot, since)
                if 0 <= t - m["t_cut"] <= _NEAR_CUT_S or 0 <= t - m["t_restore"] <= _NEAR_RESTORE_S
            ]

        if not near("pepper2"):
            break
    lease_s = rig.link["lease_ms"] / 1000
    assert m["drop_reason"].startswith("upstream lost") and m["upstream_lost_counted"] >= 1
    assert m["distance_at_cut_rad"] > 0.3  # the arm was away from the safe pose
    assert m["detect_s"] <= lease_s + 0.3
    assert m["safe_move_start_s"] <= 1.0
    # arrival: the move from the held-out arm takes ~0.45 s at Pepper's velocity and
    # acceleration limits (test_safe_move.py), after the ~lease of detection; the
    # margin is for a loaded machine (README and benchmarks/net_cut.py: the numbers)
    assert m["safe_reached_s"] <= m["safe_move_start_s"] + 0.8
    assert m["resumed_s"] <= 2.0 and m["services_back_s"] <= 2.0
    assert any(status == "executed" for status, _, _ in m["after_return"].values())
    # the other robot: served through the cut, and not disturbed by it (twice in a row)
    assert m["during_cut"][1] == "executed", (m["during_cut"], rig.lost_lines())
    assert near("pepper1"), "the window misses the cut robot's own outage"  # so it would see pepper2's
    assert not near("pepper2"), (near("pepper2"), m["t_cut"], m["t_restore"], rig.lost_lines())
