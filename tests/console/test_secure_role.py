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
