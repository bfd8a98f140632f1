"""The web side without a network: Starlette's test client against the real app."""

from __future__ import annotations

import json

import pytest
from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from apps.console.auth import Auth
from apps.console.model import ConsoleState
from apps.console.server import make_app
from tests.console.helpers import label, state, utterance

TOKEN = "a-token-of-twenty-chars"


class FakeSender:
    def __init__(self, why: str | None = None):
        self.sent: list[tuple[str, str, str]] = []
        self.why = why

    def send(self, robot: str, command: str, reason: str) -> str | None:
        self.sent.append((robot, command, reason))
        return self.why


def client(token: str = "", sender=None, timeline=None) -> tuple[TestClient, ConsoleState]:
    cs = ConsoleState(["pepper1"])
    return TestClient(make_app(cs, Auth(token), sender=sender, timeline=timeline)), cs


def next_update(ws) -> dict:
    """The next update, acked as the page does (the server sends one at a time)."""
    while True:
        m = json.loads(ws.receive_text())
        if m["type"] == "update":
            ws.send_text(json.dumps({"type": "ack", "rev": m["rev"]}))
            return m


def reply(ws) -> dict:
    while True:
        m = json.loads(ws.receive_text())
        if m["type"] != "update":
            return m


def test_the_page_and_its_assets_are_served_locally():
    c, _ = client()
    with c:
        page = c.get("/")
        assert page.status_code == 200 and "/static/console.js" in page.text
        assert "http" not in page.text.split("<body")[0].replace("http-equiv", "")  # no CDN in the head
        assert "default-src 'self'" in page.headers["content-security-policy"]
        for asset in ("console.js", "console.css"):
            assert c.get(f"/static/{asset}").status_code == 200


def test_a_token_is_asked_for_and_wrong_ones_are_counted():
    c, cs = client(TOKEN)
    with c:
        assert "Token" in c.get("/").text
        assert c.get("/api/state").status_code == 401
        bad = c.post("/login", content="token=guess", headers={"content-type": "application/x-www-form-urlencoded"})
        assert bad.status_code == 401 and "wrong token" in bad.text
        assert c.get("/?token=other").status_code == 401
        assert cs.security["rejected_logins"] == 2
        ok = c.post("/login", content=f"token={TOKEN}", headers={"content-type": "application/x-www-form-urlencoded"})
        assert ok.status_code == 200 and "/static/console.js" in ok.text  # followed the redirect, cookie set
        assert c.get("/api/state").json()["mode"] == "live"


def test_a_websocket_without_a_session_or_from_another_origin_is_refused():
    c, cs = client(TOKEN)
    with c:
        with pytest.raises(WebSocketDisconnect) as closed, c.websocket_connect("/ws") as ws:
            ws.receive_text()
        assert closed.value.code == 4401
        c.get(f"/?token={TOKEN}")
        with (
            pytest.raises(WebSocketDisconnect) as closed,
            c.websocket_connect("/ws", headers={"origin": "http://evil.example"}) as ws,
        ):
            ws.receive_text()
        assert closed.value.code == 4403
        assert cs.security["rejected_logins"] == 2
        with c.websocket_connect("/ws", headers={"origin": "http://testserver"}) as ws:
            assert next_update(ws)["robots"]["pepper1"]["utterances"] == []


def test_updates_carry_what_changed():
    c, cs = client()
    with c, c.websocket_connect("/ws") as ws:
        first = next_update(ws)
        assert first["robots"]["pepper1"]["commands"] == [] and first["security"]["rejected_logins"] == 0
        cs.on_message(utterance("u1", "Is it okay if I examine your chest?"), 1.0)
        cs.on_message(label("u1", "CONSENT"), 1.1)
        rows = {}
        while "u1" not in rows or rows["u1"]["label"] is None:
            for r in next_update(ws)["robots"].get("pepper1", {}).get("utterances", []):
                rows[r["id"]] = r
        assert rows["u1"]["text"] == "Is it okay if I examine your chest?" and rows["u1"]["path"] == "mimic"


def test_malformed_page_messages_get_an_error_and_are_counted():
    sender = FakeSender()
    c, cs = client(sender=sender)
    with c, c.websocket_connect("/ws") as ws:
        next_update(ws)
        for bad, says in (
            ("not json", "not JSON"),
            ('{"type": "command", "robot": "pepper1", "command": "selfdestruct"}', "command"),
            ('{"type": "command", "robot": "pepper7", "command": "estop"}', "not followed"),
            ('{"type": "seek", "t": 3}', "only a replay"),
        ):
            ws.send_text(bad)
            r = reply(ws)
            assert r["type"] == "error" and says in r["message"]
        ws.send_bytes(b"\x00")
        assert "binary" in reply(ws)["message"]
    assert cs.security["malformed_messages"] == 5 and sender.sent == []


def test_a_command_goes_out_and_waits_for_the_arbiter():
    sender = FakeSender()
    c, cs = client(sender=sender)
    cs.on_message(state(active=True), 1.0)
    with c, c.websocket_connect("/ws") as ws:
        next_update(ws)
        ws.send_text(json.dumps({"type": "command", "robot": "pepper1", "command": "estop", "id": "c1"}))
        r = reply(ws)
        assert r == {"type": "ack", "what": "command", "id": "c1", "command_id": 1}
        assert sender.sent == [("pepper1", "estop", "console")]
        (rec,) = cs.robots["pepper1"].commands.pending
        assert rec.command == "estop"
        cs.on_message(state(active=True, estop=True), 1.2)
        assert rec.status == "confirmed"


def test_a_command_that_cannot_be_sent_says_so():
    c, cs = client(sender=FakeSender("not sent: link down"))
    with c, c.websocket_connect("/ws") as ws:
        next_update(ws)
        ws.send_text(json.dumps({"type": "command", "robot": "pepper1", "command": "activate"}))
        r = reply(ws)
        assert r["type"] == "error" and "link down" in r["message"]
    assert cs.security["refused_commands"] == 1


def test_a_replay_takes_seek_and_play_and_refuses_commands():
    class FakeTimeline:
        def __init__(self):
            self.calls: list = []

        def seek(self, t):
            self.calls.append(("seek", t))

        def play(self, speed):
            self.calls.append(("play", speed))

        def info(self):
            return {"t": 0.0, "duration": 9.0}

    tl = FakeTimeline()
    c, cs = client(timeline=tl)
    with c, c.websocket_connect("/ws") as ws:
        assert next_update(ws)["timeline"]["duration"] == 9.0
        ws.send_text('{"type": "seek", "t": 4.5}')
        assert reply(ws) == {"type": "ack", "what": "seek"}
        ws.send_text('{"type": "play", "speed": 2}')
        assert reply(ws) == {"type": "ack", "what": "play"}
        ws.send_text('{"type": "command", "robot": "pepper1", "command": "estop"}')
        assert "replay sends no commands" in reply(ws)["message"]
    assert tl.calls == [("seek", 4.5), ("play", 2.0)]


def test_a_page_that_does_not_ack_gets_no_queue_then_the_newest_state():
    c, cs = client()
    with c, c.websocket_connect("/ws") as ws:
        first = json.loads(ws.receive_text())  # not acked
        for i in range(20):
            cs.on_message(utterance(f"u{i}", seq=i), float(i))
        ws.send_text('{"type": "ping"}')  # the replies still come; updates wait for the ack
        assert reply(ws)["type"] == "error"
        ws.send_text(json.dumps({"type": "ack", "rev": first["rev"]}))
        m = json.loads(ws.receive_text())
        assert m["type"] == "update" and len(m["robots"]["pepper1"]["utterances"]) == 20


def test_camera_frames_go_as_binary_one_batch_at_a_time():
    import numpy as np

    from common.messages import CameraFrame

    c, cs = client()
    img = np.zeros((16, 16, 3), np.uint8)
    with c, c.websocket_connect("/ws") as ws:
        next_update(ws)
        cs.on_message(CameraFrame(robot="pepper1", seq=1, t=1.0, image=img), 1.0)
        cs.encode_frames(lambda a: b"\xff\xd8first", 1.0)
        data = ws.receive_bytes()
        n = int.from_bytes(data[:4], "big")
        meta = json.loads(data[4 : 4 + n])
        assert meta["type"] == "frame" and meta["robot"] == "pepper1" and meta["seq"] == 1 and meta["last"]
        assert data[4 + n :] == b"\xff\xd8first"
        for seq in (2, 3):  # not acked yet: these wait, and only the newest goes
            cs.on_message(CameraFrame(robot="pepper1", seq=seq, t=1.0, image=img), 1.0)
            cs.encode_frames(lambda a, seq=seq: f"frame{seq}".encode(), 1.0)
        ws.send_text(json.dumps({"type": "ack", "what": "frame", "rev": meta["rev"]}))
        while True:
            m = ws.receive()
            if m.get("bytes") is not None:
                break
        data = m["bytes"]
        n = int.from_bytes(data[:4], "big")
        assert json.loads(data[4 : 4 + n])["seq"] == 3 and data[4 + n :] == b"frame3"


def test_a_loopback_page_answers_only_to_loopback_names():
    from apps.console.settings import ConsoleSettings

    cs = ConsoleState(["pepper1"])
    hosts = ConsoleSettings().allowed_hosts
    app = make_app(cs, Auth(""), allowed_hosts=hosts)
    with TestClient(app, base_url="http://127.0.0.1:8080") as ok:
        assert ok.get("/").status_code == 200
    with TestClient(app, base_url="http://[::1]:8080") as ok6:
        assert ok6.get("/api/state").status_code == 200
    with TestClient(app, base_url="http://rebound.example:8080") as evil:
        assert evil.get("/api/state").status_code == 400
        with pytest.raises(WebSocketDisconnect) as closed, evil.websocket_connect("/ws") as ws:
            ws.receive_text()
        assert closed.value.code == 4400
    assert cs.security["rejected_logins"] == 2
    assert ConsoleSettings(listen="0.0.0.0:80").allowed_hosts == ["*"]
    assert ConsoleSettings(listen="10.0.0.5:80", hostnames=["console.clinic"]).allowed_hosts == [
        "10.0.0.5",
        "console.clinic",
    ]
