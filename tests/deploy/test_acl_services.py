"""Liveliness and service state under the ACL: a host announces and reports only the
services its role runs, for its robots; a monitor publishes nothing (TLS router with
the site's access control on loopback)."""

from __future__ import annotations

import threading
import time

from common import keys
from common.codec import decode, encode
from common.messages import MotionState, ServiceState
from common.presence import alive_services
from common.secure import ROLES, AclHost, acl_json
from common.service import StatePublisher
from tests.conftest import Collector, wait_matched

ABSENCE_S = 0.5


def _alive(bus, want: tuple[str, str], timeout: float = 10.0) -> dict:
    """alive_services as seen by ``bus`` once (robot, service) ``want`` shows (or timeout)."""
    deadline = time.monotonic() + timeout
    seen: dict = {}
    while time.monotonic() < deadline:
        seen = alive_services(bus, 0.5)
        if want[1] in seen.get(want[0], {}):
            break
        threading.Event().wait(0.1)
    return seen


def test_forged_liveliness_from_another_robot_host_never_reaches_the_robot(site):
    robot1 = site.host("robot-pepper1", "motion")
    forged = [
        site.host("robot-pepper2", "gsd", robot="pepper1"),  # another robot's host, pepper1's gsd
        site.host("robot-pepper2", "sgen", robot="*"),  # ... or sgen for every robot
        site.host("robot-pepper2", "gsd", robot="pepper2"),  # its own robot, but not its role's service
        site.host("monitor-1", "motion", robot="pepper1"),
        site.host("intruder", "gsd", robot="pepper1"),
    ]
    for bus in forged:
        bus.announce()
    site.host("robot-pepper2", "asr", robot="pepper2").announce()  # allowed: the control
    site.host("gpu-pc", "gsd", robot="*").announce()  # allowed: gsd for every robot, under "all"
    _alive(robot1, ("pepper2", "asr"))
    _alive(robot1, ("all", "gsd"))
    time.sleep(ABSENCE_S)
    seen = alive_services(robot1, 1.0)
    assert set(seen.get("pepper2", {})) == {"asr"} and set(seen.get("all", {})) == {"gsd"}
    assert "pepper1" not in seen  # nothing announced for pepper1 by anyone but its own host


def test_service_state_only_from_the_services_of_a_hosts_role(site):
    robot1 = site.host("robot-pepper1", "motion")
    states = Collector()
    robot1.subscribe_raw(f"{keys.PREFIX}/*/{keys.SERVICE_STATE}/*", states)
    for cn, svc, robot in (
        ("robot-pepper2", "motion", "pepper1"),  # another robot's arbiter state
        ("robot-pepper2", "gsd", "pepper2"),  # not its role's
        ("monitor-1", "motion", "pepper1"),  # a monitor publishes nothing
        ("intruder", "sgen", "pepper1"),
    ):
        StatePublisher(site.host(cn, svc, robot=robot)).publish_once()
    StatePublisher(site.host("gpu-pc", "sgen", robot="*")).publish_once()  # allowed: the control
    states.wait_for(1)
    time.sleep(ABSENCE_S)
    got = [decode(s.payload.to_bytes(), ServiceState) for s in states.items]
    assert [(m.robot, m.service) for m in got] == [("all", "sgen")]


def test_a_monitor_reads_motion_and_states_but_its_motion_state_reaches_nobody(site):
    robot1 = site.host("robot-pepper1", "motion")
    monitor = site.host("monitor-1", "dashboard")
    on_robot, on_monitor, monitor_states = Collector(), Collector(), Collector()
    robot1.subscribe(keys.MOTION_STATE, MotionState, on_robot)
    monitor.subscribe(keys.MOTION_STATE, MotionState, on_monitor)
    monitor.subscribe_raw(keys.state_key("pepper1", "motion"), monitor_states)
    wait_matched(robot1, keys.key("pepper1", keys.MOTION_STATE))
    state = MotionState(robot="pepper1", active=True, estop=False, backend="fake", pose=[0.0] * 12)
    monitor.session.put(keys.key("pepper1", keys.MOTION_STATE), encode(state))
    robot1.publish(keys.MOTION_STATE, state.model_copy(update={"backend": "real"}))
    StatePublisher(robot1).publish_once()
    # the monitor hears its own put inside its own session, and what the robot publishes
    assert sorted(m.backend for m in on_monitor.wait_for(2)) == ["fake", "real"] and monitor_states.wait_for(1)
    time.sleep(ABSENCE_S)
    assert [m.backend for m in on_robot.items] == ["real"]


def test_acl_json_gives_each_host_the_liveliness_and_state_keys_of_its_role_and_robots():
    acl = acl_json(
        {
            "robot-pepper1": AclHost(role="robot", robots=["pepper1"]),
            "gpu-pc": AclHost(role="gpu"),
            "monitor-1": AclHost(role="monitor"),
        }
    )
    rules = {r["id"]: r for r in acl["rules"]}
    policies = {p["id"]: p["rules"] for p in acl["policies"]}
    robot = rules["robot-pepper1/announce"]
    assert robot["flows"] == ["ingress"] and "liveliness_token" in robot["messages"] and "put" in robot["messages"]
    assert set(robot["key_exprs"]) == {
        k for s in ROLES["robot"].services for k in (f"medgest/pepper1/alive/{s}/*", f"medgest/pepper1/state/{s}")
    }
    assert set(rules["gpu-pc/announce"]["key_exprs"]) == {
        "medgest/*/alive/gsd/*",
        "medgest/*/state/gsd",
        "medgest/*/alive/sgen/*",
        "medgest/*/state/sgen",
    }
    assert "monitor-1/announce" not in rules  # a monitor announces nothing
    # what every host shares lets it read, never put, declare a token or reply
    read_in = rules["common/read-in"]
    assert read_in["flows"] == ["ingress"]
    assert not {"put", "delete", "reply", "liveliness_token", "declare_queryable"} & set(read_in["messages"])
    assert rules["common/read-out"]["flows"] == ["egress"]
    for pid, ids in policies.items():
        ingress = [rules[i] for i in ids if "ingress" in rules[i]["flows"] and "put" in rules[i]["messages"]]
        for r in ingress:  # no ingress put on liveliness / state keys outside the host's own services
            own = pid.split("/")[0]
            if any(k.split("/")[2] in (keys.ALIVE, keys.SERVICE_STATE) for k in r["key_exprs"]):
                assert r["id"] == f"{own}/announce"
