"""Page messages, tokens and settings: what is refused, and how it is said."""

import typing

import pytest
from pydantic import ValidationError

from apps.console.auth import MAX_FAILURES, Auth
from apps.console.protocol import CommandIn, PlayIn, ProtocolError, SeekIn, parse
from apps.console.settings import ConsoleSettings, split_listen
from common.messages import MotionCommand


def test_page_commands_are_exactly_the_motion_commands():
    ours = typing.get_args(CommandIn.model_fields["command"].annotation)
    theirs = typing.get_args(MotionCommand.model_fields["command"].annotation)
    assert set(ours) == set(theirs)


def test_valid_messages_parse():
    assert parse('{"type": "command", "robot": "pepper1", "command": "estop", "id": "c1"}') == CommandIn(
        type="command", robot="pepper1", command="estop", id="c1"
    )
    assert parse('{"type": "seek", "t": 1.5}') == SeekIn(type="seek", t=1.5)
    assert parse('{"type": "play", "speed": 0}') == PlayIn(type="play", speed=0)


@pytest.mark.parametrize(
    "text, says",
    [
        ("estop", "not JSON"),
        ("[1, 2]", "JSON object"),
        ('{"type": "shell", "cmd": "rm"}', "unknown message type 'shell'"),
        ('{"type": "command", "robot": "pepper1", "command": "dance"}', "command: Input should be"),
        ('{"type": "command", "robot": "pepper1", "command": "estop", "speed": 9}', "speed: unknown field"),
        ('{"type": "command", "robot": "../x", "command": "estop"}', "robot:"),
        ('{"type": "command", "robot": "pepper1", "command": "estop", "reason": "a\\nb"}', "reason:"),
        ('{"type": "seek", "t": -1}', "t: Input should be greater"),
        ('{"type": "play", "speed": 1e9}', "speed:"),
        ("{" + " " * 5000 + "}", "over 4096"),
    ],
)
def test_malformed_messages_get_one_line(text, says):
    with pytest.raises(ProtocolError, match=None) as err:
        parse(text)
    assert says in str(err.value) and "\n" not in str(err.value)


def test_token_login_and_lockout():
    now = [0.0]
    auth = Auth("s3cret-token-0123456789", clock=lambda: now[0])
    assert auth.required and not auth.has_session(None) and not auth.has_session("x")
    assert auth.login("10.0.0.9", "s3cret-token-0123456789")
    assert auth.has_session(auth.session_value())
    for _ in range(MAX_FAILURES):
        assert not auth.login("10.0.0.9", "guess")
    assert auth.locked_out("10.0.0.9") and not auth.login("10.0.0.9", "s3cret-token-0123456789")
    assert not auth.locked_out("10.0.0.8")  # only that address
    now[0] = 61.0
    assert auth.login("10.0.0.9", "s3cret-token-0123456789")
    assert Auth("").has_session(None)


def test_settings_loopback_by_default_and_a_token_elsewhere(tmp_path):
    s = ConsoleSettings()
    assert s.listen == "127.0.0.1:8080" and not s.needs_token and s.url == "http://127.0.0.1:8080/"
    assert ConsoleSettings(listen="0.0.0.0:8080").needs_token
    assert ConsoleSettings(listen="[::1]:9000").url == "http://[::1]:9000/"
    pem = tmp_path / "c.pem"
    pem.write_text("-----BEGIN CERTIFICATE-----\n")
    mtls = ConsoleSettings(listen="10.0.0.5:8443", tls_cert=pem, tls_key=pem, tls_ca=pem)
    assert not mtls.needs_token and mtls.url.startswith("https://")


@pytest.mark.parametrize(
    "fields, says",
    [
        ({"listen": "8080"}, "HOST:PORT"),
        ({"listen": "127.0.0.1:99999"}, "port 0-65535"),
        ({"token": "short"}, "at least 16"),
        ({"robots": ["bad/robot"]}, "robot id"),
        ({"tls_cert": "/nonexistent.pem", "tls_key": "/nonexistent.pem"}, "does not exist"),
        ({"frobnicate": 1}, "Extra inputs"),
    ],
)
def test_bad_settings_say_what_is_wrong(fields, says):
    with pytest.raises(ValidationError, match=says):
        ConsoleSettings(**fields)


def test_split_listen():
    assert split_listen("[::1]:8080") == ("::1", 8080)
    with pytest.raises(ValueError):
        split_listen(":80")
