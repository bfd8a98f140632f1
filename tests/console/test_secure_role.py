"""The console's ACL role: it reads the robot's streams, never the microphone's, and
publishes operator commands only."""

from common import keys
from common.secure import ROLES, AclHost, acl_json


def test_console_role_publishes_operator_commands_only():
    role = ROLES["console"]
    assert role.publish == (keys.MOTION_COMMAND,)
    assert {keys.UTTERANCE, keys.LABEL, keys.CAMERA, keys.MOTION_STATE, keys.MOTION_OUTCOME} <= set(role.subscribe)
    assert keys.AUDIO not in role.subscribe and keys.SGEN_BVH not in role.subscribe


def test_console_acl_rules_name_only_its_robots_and_streams():
    acl = acl_json({"console-1": AclHost(role="console", robots=["pepper1"])})
    rules = {r["id"]: r for r in acl["rules"]}
    pub_in = rules["console-1/pub-in"]
    assert pub_in["flows"] == ["ingress"] and "put" in pub_in["messages"]
    assert pub_in["key_exprs"] == [
        keys.key("pepper1", keys.MOTION_COMMAND),
        f"{keys.key('pepper1', keys.MOTION_COMMAND)}/@adv/**",
    ]
    sub_out = rules["console-1/sub-out"]
    assert keys.key("pepper1", keys.MOTION_STATE) in sub_out["key_exprs"]
    assert not any("audio" in k or "pepper2" in k for k in sub_out["key_exprs"])
    (policy,) = acl["policies"]
    assert policy["subjects"] == ["console-1"] and "console-1/pub-in" in policy["rules"]


def test_through_a_site_router_the_console_reads_state_and_sends_commands_only(tmp_path):
    """A TLS router with access control: the console host (role console) gets the
    robot's motion state and its commands reach the arbiter's host; a label it tries to
    publish and the robot's audio are dropped by the router."""
    import time

    from apps.console.live import LiveBus
    from apps.console.model import ConsoleState
    from common.bus import Bus, TransportConfig
    from common.messages import AudioChunk, Label, MotionCommand
    from tests.conftest import Collector, free_port, wait_matched
    from tests.console.conftest import wait_until
    from tests.console.helpers import label, state
    from tests.deploy import helpers as h
    from tests.deploy.conftest import make_certs, tls_for

    certs = make_certs(tmp_path / "certs", "router:127.0.0.1", "robot-pepper1", "console-1")
    acl = {
        "robot-pepper1": AclHost(role="robot", robots=["pepper1"]),
        "console-1": AclHost(role="console", robots=["pepper1"]),
    }
    endpoint = f"tls/127.0.0.1:{free_port()}"
    router_t = TransportConfig(mode="router", listen=[endpoint], tls=tls_for(certs, "router"), acl=acl)

    def host(name: str, service: str) -> Bus:
        return Bus(TransportConfig(mode="client", connect=[endpoint], tls=tls_for(certs, name)), service)

    with Bus(router_t, "router"), host("robot-pepper1", "motion") as robot, host("console-1", "console") as console:
        cs = ConsoleState(["pepper1"])
        live = LiveBus(console, cs).start()
        leaked = Collector()
        console.subscribe(keys.AUDIO, AudioChunk, leaked)
        commands, labels = Collector(), Collector()
        robot.subscribe(keys.MOTION_COMMAND, MotionCommand, commands)
        robot.subscribe(keys.LABEL, Label, labels)
        wait_matched(robot, keys.key("pepper1", keys.MOTION_STATE))
        robot.publish(keys.AUDIO, h.audio(0))
        deadline = time.monotonic() + 15
        while cs.robots["pepper1"].flags is None and time.monotonic() < deadline:
            robot.publish(keys.MOTION_STATE, state(active=True))
            wait_until(cs, lambda: cs.robots["pepper1"].flags is not None, 0.2)
        assert cs.robots["pepper1"].flags is not None, "the console never got the robot's motion state"

        wait_matched(console, keys.key("pepper1", keys.MOTION_COMMAND))
        console.publish(keys.LABEL, label("u1"))  # not the console's to publish: dropped
        assert live.send("pepper1", "estop", "console test") is None
        (cmd,) = commands.wait_for(1)
        assert cmd.command == "estop" and cmd.reason == "console test"
        time.sleep(0.5)  # the label went before the command on the same link, the audio before the state
        assert labels.items == [] and leaked.items == []
        live.close()
