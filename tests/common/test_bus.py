import threading
import time

import numpy as np

from common import keys
from common.bus import Bus, TransportConfig, zenoh_config
from common.codec import encode
from common.messages import Label, SpeechAct, Trajectory
from common.presence import alive_services
from tests.conftest import wait_matched


def label(uid="u1", robot="pepper1"):
    return Label(
        robot=robot,
        utterance_id=uid,
        label=SpeechAct.CONSENT,
        confidence=0.9,
        backend="test",
        latency_ms=1.0,
        t0=0.0,
        t1=1.0,
    )


def test_typed_messages_flow_and_malformed_are_counted(bus_pair, collector):
    a, b = bus_pair
    b.subscribe(keys.LABEL, Label, collector)
    wait_matched(a, keys.key("pepper1", keys.LABEL))
    a.publish_raw(keys.key("pepper1", keys.LABEL), b"\x93garbage")
    wrong_type = Trajectory(robot="pepper1", utterance_id="x", source="sgen", times=[0.0], angles=np.zeros((1, 12)))
    a.publish_raw(keys.key("pepper1", keys.LABEL), encode(wrong_type))
    a.publish(keys.LABEL, label())
    got = collector.wait_for(1)
    assert [m.utterance_id for m in got] == ["u1"]
    assert b.counters["rejected.gsd/label"] == 2
    assert "expected Label" in b.last_reject or "msgpack" in b.last_reject


def test_message_robot_must_match_its_key(bus_pair, collector):
    a, b = bus_pair
    b.subscribe(keys.LABEL, Label, collector, robot="*")
    wait_matched(a, keys.key("pepper2", keys.LABEL))
    a.publish(keys.LABEL, label(robot="pepper3"), robot="pepper2")
    a.publish(keys.LABEL, label("ok", robot="pepper2"))
    got = collector.wait_for(1)
    assert [m.utterance_id for m in got] == ["ok"] and b.counters["rejected"] == 1


def test_a_failing_handler_does_not_kill_the_subscription(bus_pair, collector):
    a, b = bus_pair
    calls = []

    def handler(msg):
        calls.append(msg)
        if len(calls) == 1:
            raise RuntimeError("bug")
        collector(msg)

    b.subscribe(keys.LABEL, Label, handler)
    wait_matched(a, keys.key("pepper1", keys.LABEL))
    a.publish(keys.LABEL, label("first"))
    a.publish(keys.LABEL, label("second"))
    assert [m.utterance_id for m in collector.wait_for(1)] == ["second"]
    assert b.counters["handler_errors"] == 1


def test_liveliness_lists_services_per_robot_and_drops_closed_ones(endpoint):
    hub = Bus(TransportConfig(listen=[endpoint]), "status")
    gsd = Bus(TransportConfig(connect=[endpoint], robot="pepper7"), "gsd")
    with hub, gsd:
        gsd.announce()
        seen = threading.Event()
        gone = threading.Event()

        def on_token(sample):
            (gone if str(sample.kind).endswith("DELETE") else seen).set()

        hub.session.liveliness().declare_subscriber(keys.alive_pattern(), on_token, history=True)
        assert seen.wait(5)
        assert "gsd" in alive_services(hub)["pepper7"]
        gsd.close()
        assert gone.wait(5)
        assert "pepper7" not in alive_services(hub)


def test_a_process_serving_named_robots_announces_itself_for_each(endpoint):
    hub = Bus(TransportConfig(listen=[endpoint]), "status")
    console = Bus(TransportConfig(connect=[endpoint], robot="pepper1"), "console")
    with hub, console:
        console.announce("pepper1")
        console.announce("pepper2")
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and len(alive_services(hub, 0.5)) < 2:
            pass
        alive = alive_services(hub, 0.5)
        assert alive["pepper1"]["console"] == alive["pepper2"]["console"] and "all" not in alive
        console.close()
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and alive_services(hub, 0.5):
            pass
        assert alive_services(hub, 0.5) == {}


def test_default_config_is_loopback_without_multicast():
    conf = str(zenoh_config(TransportConfig()))
    assert "127.0.0.1:7447" in conf
    t = TransportConfig(mode="client", connect=["tcp/10.1.2.3:7447"])
    assert "10.1.2.3" in str(zenoh_config(t))


def test_history_older_than_its_window_never_reaches_the_handler_but_is_counted_and_offered(endpoint, monkeypatch):
    """A subscriber that starts after every cached label is past the stream's max_age_s
    (zenoh-ext then hands it the whole cache) gets them as expired, with their age."""
    from common import qos

    monkeypatch.setitem(
        qos.QOS, keys.LABEL, qos.QoS(qos._FRESH.congestion, qos._FRESH.priority, history=16, max_age_s=1.0)
    )
    pub = Bus(TransportConfig(listen=[endpoint]), "test-pub")
    with pub:
        pub.publish(keys.LABEL, label("old1"))
        pub.publish(keys.LABEL, label("old2"))
        time.sleep(1.6)
        fresh: list[str] = []
        expired: list[tuple[str, float]] = []
        done = threading.Event()

        def on_expired(m: Label, age: float) -> None:
            expired.append((m.utterance_id, age))
            if len(expired) == 2:
                done.set()

        with Bus(TransportConfig(connect=[endpoint]), "test-sub") as sub:
            sub.subscribe(keys.LABEL, Label, lambda m: fresh.append(m.utterance_id), on_expired=on_expired)
            assert done.wait(10), expired
            wait_matched(pub, keys.key("pepper1", keys.LABEL))
            pub.publish(keys.LABEL, label("new"))
            deadline = time.monotonic() + 5
            while not fresh and time.monotonic() < deadline:
                time.sleep(0.02)
            assert fresh == ["new"]
            assert sorted(u for u, _ in expired) == ["old1", "old2"] and all(1.5 < a < 10 for _, a in expired)
            assert sub.counters["expired.gsd/label"] == 2 and sub.counters["received.gsd/label"] == 1


def test_counters_are_added_and_maxed_under_the_bus_lock_and_show_in_the_snapshot(bus_pair):
    a, _ = bus_pair
    a.count("jobs")
    a.count("jobs", 2)
    a.note_max("busy_ms", 5)
    a.note_max("busy_ms", 3)
    snap = a.snapshot()
    assert snap["jobs"] == 3 and snap["busy_ms"] == 5
