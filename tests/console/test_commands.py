"""Operator commands are confirmed only by the arbiter's state, refused with a reason."""

import pytest

from apps.console.commands import ArbiterFlags, CommandTracker

ACTIVE = ArbiterFlags(active=True, estop=False)
STOPPED = ArbiterFlags(active=False, estop=True)
INACTIVE = ArbiterFlags(active=False, estop=False)


def test_estop_stays_pending_until_a_state_shows_it():
    t = CommandTracker(timeout_s=2.0)
    rec = t.sent("estop", "console", 10.0, ACTIVE)
    assert rec.status == "pending"
    assert not t.on_state(ACTIVE, 10.1) and rec.status == "pending"
    assert t.on_state(STOPPED, 10.2)
    assert rec.status == "confirmed" and rec.as_json()["confirm_ms"] == pytest.approx(200.0)


def test_activate_while_estopped_is_refused_with_the_reason():
    t = CommandTracker(timeout_s=1.0)
    rec = t.sent("activate", "console", 0.0, STOPPED)
    t.on_state(STOPPED, 0.5)
    assert not t.expire(0.9, STOPPED, arbiter_alive=True)
    assert t.expire(1.0, STOPPED, arbiter_alive=True)
    assert rec.status == "refused" and "release first" in rec.detail


def test_no_arbiter_and_no_state_are_told_apart():
    t = CommandTracker(timeout_s=1.0)
    a = t.sent("deactivate", "", 0.0, None)
    b = t.sent("estop", "", 0.0, ACTIVE)
    t.expire(5.0, None, arbiter_alive=False)
    assert a.status == b.status == "refused" and "no motion arbiter" in a.detail
    c = t.sent("estop", "", 6.0, ACTIVE)
    t.expire(8.0, ACTIVE, arbiter_alive=True)
    assert "did not show it" in c.detail


def test_a_command_whose_effect_already_holds_is_confirmed_at_once():
    t = CommandTracker()
    rec = t.sent("release", "", 0.0, INACTIVE)
    assert rec.status == "confirmed" and rec.detail == "already released" and not t.pending


def test_undelivered_and_unknown_commands():
    t = CommandTracker()
    rec = t.sent("estop", "", 0.0, ACTIVE)
    t.undelivered(rec, "not sent: link down", 0.1)
    assert rec.status == "refused" and rec.detail == "not sent: link down"
    with pytest.raises(ValueError, match="accepted"):
        t.sent("fly", "", 0.0, ACTIVE)
    assert len(t.as_json()) == 1
