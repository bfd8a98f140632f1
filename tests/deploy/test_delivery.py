"""Recoverable streams (common.qos): nothing lost when a consumer restarts."""

from __future__ import annotations

from common import keys
from common.bus import Bus, TransportConfig
from common.messages import Label, MotionCommand, Utterance
from common.qos import qos_for
from tests.conftest import Collector, wait_matched
from tests.deploy import helpers as h


def test_the_reliable_streams_are_recoverable_and_commands_are_not():
    for s in (keys.UTTERANCE, keys.LABEL, keys.MIMIC_TRAJECTORY, keys.SGEN_TRAJECTORY, keys.MOTION_OUTCOME):
        assert qos_for(s).recoverable, s
    assert not qos_for(keys.MOTION_COMMAND).recoverable
    assert not qos_for(keys.CAMERA).recoverable
    # a classifier that was down catches up on minutes of sentences, while a restarted
    # arbiter is offered only recent gestures
    assert qos_for(keys.UTTERANCE).max_age_s >= 60
    assert all(qos_for(s).max_age_s <= 30 for s in (keys.LABEL, keys.MIMIC_TRAJECTORY, keys.SGEN_TRAJECTORY))


def _restart_consumer(make_consumer, producer: Bus, robot_sub: str) -> list[str]:
    first = Collector()
    consumer = make_consumer()
    consumer.subscribe(keys.UTTERANCE, Utterance, first, robot=robot_sub)
    wait_matched(producer, keys.key("pepper1", keys.UTTERANCE))
    for i in range(3):
        producer.publish(keys.UTTERANCE, h.utterance(i))
    assert len(first.wait_for(3)) == 3
    consumer.close()  # the classifier dies...
    for i in range(3, 8):  # ...while the clinician goes on talking
        producer.publish(keys.UTTERANCE, h.utterance(i))
    again = Collector()
    consumer = make_consumer()  # ...and comes back
    consumer.subscribe(keys.UTTERANCE, Utterance, again, robot=robot_sub)
    got = [u.utterance_id for u in again.wait_for(8)]
    producer.publish(keys.UTTERANCE, h.utterance(8))
    got = [u.utterance_id for u in again.wait_for(9)]
    consumer.close()
    return got


def test_a_restarted_consumer_gets_what_it_missed_in_order(endpoint):
    with Bus(TransportConfig(listen=[endpoint]), "asr") as asr:
        got = _restart_consumer(lambda: Bus(TransportConfig(connect=[endpoint]), "gsd").__enter__(), asr, "pepper1")
    # at least once: the history holds the three it had already seen, then the five
    # it missed, in order, then live again
    assert got == [f"pepper1-u{i:04d}" for i in range(9)]


def test_a_restarted_consumer_for_every_robot_catches_up_through_the_secure_router(site):
    asr = site.host("robot-pepper1", "asr")
    got = _restart_consumer(lambda: site.host("gpu-pc", "gsd", robot="*"), asr, "*")
    assert got == [f"pepper1-u{i:04d}" for i in range(9)]


def test_commands_are_never_replayed_to_a_restarted_arbiter(endpoint):
    with Bus(TransportConfig(listen=[endpoint]), "cli") as cli:
        first = Collector()
        with Bus(TransportConfig(connect=[endpoint]), "motion") as motion:
            motion.subscribe(keys.MOTION_COMMAND, MotionCommand, first)
            wait_matched(cli, keys.key("pepper1", keys.MOTION_COMMAND))
            cli.publish(keys.MOTION_COMMAND, h.command("activate"))
            assert first.wait_for(1)
        again, labels = Collector(), Collector()
        with Bus(TransportConfig(connect=[endpoint]), "motion") as motion:
            motion.subscribe(keys.MOTION_COMMAND, MotionCommand, again)
            motion.subscribe(keys.LABEL, Label, labels)
            wait_matched(cli, keys.key("pepper1", keys.LABEL))
            cli.publish(keys.LABEL, h.label("u1"))
            assert labels.wait_for(1)
            assert again.items == []


def test_a_router_restart_loses_nothing(endpoint):
    """The services of a host reach its router on loopback: when it restarts they
    reconnect by themselves, and what was published meanwhile is recovered."""

    def router() -> Bus:
        return Bus(TransportConfig(mode="router", listen=[endpoint]), "router").__enter__()

    r = router()
    got = Collector()
    with (
        Bus(TransportConfig(mode="client", connect=[endpoint]), "gsd") as gsd,
        Bus(TransportConfig(mode="client", connect=[endpoint]), "asr") as asr,
    ):
        gsd.subscribe(keys.UTTERANCE, Utterance, got)
        wait_matched(asr, keys.key("pepper1", keys.UTTERANCE))
        asr.publish(keys.UTTERANCE, h.utterance(0))
        assert got.wait_for(1)
        r.close()
        for i in range(1, 4):  # said while the router is down
            asr.publish(keys.UTTERANCE, h.utterance(i))
        r = router()
        try:
            wait_matched(asr, keys.key("pepper1", keys.UTTERANCE))
            asr.publish(keys.UTTERANCE, h.utterance(4))
            assert [u.seq for u in got.wait_for(5)] == [0, 1, 2, 3, 4]
        finally:
            r.close()
