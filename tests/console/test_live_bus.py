"""The console against the real motion arbiter over two zenoh peers on 127.0.0.1."""

from __future__ import annotations

import time

from common import keys
from tests.console.conftest import Chain, wait_until
from tests.console.helpers import label, utterance


def arbiter(chain: Chain) -> dict:
    return chain.state.delta(0)[1]["robots"]["pepper1"].get("arbiter", {})


def command(chain: Chain, what: str):
    rec = chain.state.command_sent("pepper1", what, "test", time.time())
    assert chain.live.send("pepper1", what, "test") is None

    # the server ticks the state every 0.1 s (overdue commands are refused); here the wait does
    def answered() -> bool:
        chain.state.tick(time.time())
        return rec.status != "pending"

    assert wait_until(chain.state, answered), what
    return rec


def test_the_console_follows_the_arbiter_and_its_commands_are_confirmed_or_refused(chain):
    cs = chain.state
    assert wait_until(cs, lambda: arbiter(chain).get("mode") == "inactive" and cs.robots["pepper1"].alive("motion"))
    assert arbiter(chain)["backend"] == "record"
    chain.arbiter_bus.publish(keys.UTTERANCE, utterance("u1", "Take a deep breath in for me"))
    chain.arbiter_bus.publish(keys.LABEL, label("u1", "INSTRUCTION"))

    def row():
        return cs.robots["pepper1"].rows.get("u1")

    # inactive: the arbiter drops the gesture and says why (no trajectory needed)
    assert wait_until(cs, lambda: row() is not None and row().status == "dropped")
    assert row().label == "INSTRUCTION" and row().text == "Take a deep breath in for me" and row().reason

    assert command(chain, "activate").status == "confirmed"
    assert arbiter(chain)["mode"] == "active"
    rec = command(chain, "estop")
    assert rec.status == "confirmed" and rec.detail == "arbiter reports e-stopped"
    assert arbiter(chain)["mode"] == "e-stopped"
    assert wait_until(cs, lambda: (cs.robots["pepper1"].last_command or {}).get("command") == "estop")

    refused = command(chain, "activate")  # the arbiter ignores an activate while e-stopped
    assert refused.status == "refused" and "release first" in refused.detail
    assert command(chain, "release").status == "confirmed"
    assert arbiter(chain)["mode"] == "inactive"


def test_an_arbiter_that_goes_is_warned_about(chain):
    cs = chain.state
    assert wait_until(cs, lambda: cs.robots["pepper1"].alive("motion"))
    chain.stop_arbiter()
    chain.arbiter_bus.close()  # its liveliness token goes with its session
    assert wait_until(cs, lambda: not cs.robots["pepper1"].alive("motion"))
    assert cs.delta(0)[1]["robots"]["pepper1"]["services"]["motion"]["lost_at"] is not None
    rec = cs.command_sent("pepper1", "estop", "test", time.time())
    assert wait_until(cs, lambda: (cs.tick(time.time()), rec.status != "pending")[1])
    assert "no motion arbiter" in rec.detail


def test_frame_gate_lets_one_frame_per_period_and_robot_through():
    from apps.console.live import FrameGate

    now = [0.0]
    gate = FrameGate(5.0, clock=lambda: now[0])
    assert gate.admit("pepper1") and not gate.admit("pepper1") and gate.admit("pepper2")
    now[0] = 0.19
    assert not gate.admit("pepper1")
    now[0] = 0.2
    assert gate.admit("pepper1")


def test_the_console_going_away_moves_and_stops_nothing(chain):
    from common.messages import MotionState
    from tests.conftest import Collector

    cs = chain.state
    assert wait_until(cs, lambda: arbiter(chain).get("mode") == "inactive")
    assert command(chain, "activate").status == "confirmed"
    states = Collector()
    chain.arbiter_bus.subscribe(keys.MOTION_STATE, MotionState, states)
    chain.live.close()
    chain.console_bus.close()  # the console is gone: its session, subscriptions and token with it
    n = len(states.wait_for(1, 5))
    later = states.wait_for(n + 5, 10)  # the arbiter keeps publishing, half a second at 10 Hz
    assert len(later) >= n + 5
    assert all(s.active and not s.estop for s in later)
    assert later[-1].counters.get("command.activate") == 1
    assert not any(k.startswith("command.") and k != "command.activate" for k in later[-1].counters)
