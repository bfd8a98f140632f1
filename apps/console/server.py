"""The console's web side: one page, its local assets, a JSON snapshot and a websocket.

Routes: ``/`` the page (or the login form while a token is needed), ``/login``
(POST token=...), ``/static/*`` (every asset is in apps/console/static: no CDN),
``/api/state`` (the whole state as JSON), ``/ws`` (updates out, commands in).
Each page gets the parts that changed since its last update, at most
``max_update_hz`` times a second, and the newest camera frames as binary messages
(4-byte header length, a JSON header, the JPEG) on a flow of their own; each flow has
one message (batch) in flight until the page acks it, so a slow page skips states and
frames, it never queues them, and text never waits behind images.
A wrong token, a websocket from another origin and a malformed page message are
logged, counted (shown on every page) and answered with a clear error.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import time
from collections.abc import AsyncIterator, Callable
from html import escape
from pathlib import Path
from typing import Any, Protocol
from urllib.parse import parse_qs, urlsplit

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import HTMLResponse, JSONResponse, PlainTextResponse, RedirectResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from apps.console.auth import COOKIE, Auth
from apps.console.model import ConsoleState
from apps.console.protocol import AckIn, CommandIn, PlayIn, ProtocolError, SeekIn, parse

log = logging.getLogger(__name__)
STATIC = Path(__file__).parent / "static"
HEADERS = {
    "Content-Security-Policy": "default-src 'self'; img-src 'self' blob:; connect-src 'self'; frame-ancestors 'none'",
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "no-referrer",
    "Cache-Control": "no-store",
}


class Sender(Protocol):
    def send(self, robot: str, command: str, reason: str) -> str | None: ...


class Timeline(Protocol):
    def seek(self, t: float) -> None: ...

    def play(self, speed: float) -> None: ...

    def info(self) -> dict[str, Any]: ...


def _page(name: str, **subst: str) -> HTMLResponse:
    html = (STATIC / name).read_text()
    for k, v in subst.items():
        html = html.replace("{{" + k + "}}", escape(v))
    return HTMLResponse(html, headers=HEADERS)


def _client(scope_client: Any) -> str:
    return scope_client.host if scope_client else "?"


class HostCheck:
    """Refuses a request whose Host header is not one the page is served as: a page on
    loopback without a token must not answer a site whose name was made to point at
    127.0.0.1 (DNS rebinding). Refusals are logged and counted."""

    def __init__(self, app: Any, state: ConsoleState, allowed: list[str]):
        self.app, self.state, self.allowed = app, state, {h.lower() for h in allowed}

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        if scope["type"] in ("http", "websocket") and "*" not in self.allowed:
            raw = dict(scope.get("headers") or []).get(b"host", b"").decode("latin-1")
            host = raw.rsplit(":", 1)[0] if not raw.endswith("]") else raw
            host = host.strip("[]").lower()
            if host not in self.allowed:
                log.warning("request for host %r refused (the page is %s)", raw, ", ".join(sorted(self.allowed)))
                self.state.count("rejected_logins", f"request for host {raw!r} refused")
                if scope["type"] == "websocket":
                    await send({"type": "websocket.close", "code": 4400})
                else:
                    await PlainTextResponse("unknown host", status_code=400)(scope, receive, send)
                return
        await self.app(scope, receive, send)


def make_app(
    state: ConsoleState,
    auth: Auth,
    sender: Sender | None = None,
    timeline: Timeline | None = None,
    max_update_hz: float = 30.0,
    tick: Callable[[float], None] | None = None,
    allowed_hosts: list[str] | None = None,
) -> Starlette:
    """The ASGI app. ``sender`` sends operator commands (live); ``timeline`` scrubs a
    recording (replay); ``tick(now)`` runs every 0.1 s (camera frames, command timeouts);
    ``allowed_hosts``: the Host names the page answers to (None or "*": any)."""
    mode = "replay" if timeline is not None else "live"
    min_interval = 1.0 / max_update_hz

    def login_page(error: str = "", status: int = 200) -> HTMLResponse:
        r = _page("login.html", error=error)
        r.status_code = status
        return r

    def reject_login(request: Request, why: str) -> HTMLResponse:
        who = _client(request.client)
        log.warning("login rejected from %s: %s", who, why)
        state.count("rejected_logins", f"login rejected from {who}: {why}")
        return login_page(why, 401 if "locked" not in why else 429)

    def try_login(request: Request, token: str, then: str = "/") -> Response:
        who = _client(request.client)
        if auth.locked_out(who):
            return reject_login(request, "too many wrong tokens from this address: locked for a minute")
        if not auth.login(who, token):
            return reject_login(request, "wrong token")
        r = RedirectResponse(then, status_code=303)
        r.set_cookie(
            COOKIE, auth.session_value(), httponly=True, samesite="strict", secure=request.url.scheme == "https"
        )
        return r

    async def index(request: Request) -> Response:
        if not auth.has_session(request.cookies.get(COOKIE)):
            token = request.query_params.get("token")
            return login_page() if token is None else try_login(request, token)
        return _page("index.html", mode=mode)

    async def login(request: Request) -> Response:
        body = (await request.body())[:4096].decode("utf-8", "replace")
        token = (parse_qs(body).get("token") or [""])[0]
        return try_login(request, token)

    async def api_state(request: Request) -> Response:
        if not auth.has_session(request.cookies.get(COOKIE)):
            return JSONResponse({"error": "log in first"}, status_code=401, headers=HEADERS)
        rev, delta = state.delta(0)
        return JSONResponse(_update(rev, delta), headers=HEADERS)

    def _update(rev: int, delta: dict[str, Any]) -> dict[str, Any]:
        out = {"type": "update", "rev": rev, "mode": mode, "sent_at": time.time(), **delta}
        if timeline is not None:
            out["timeline"] = timeline.info()
        return out

    async def ws_endpoint(ws: WebSocket) -> None:
        origin = ws.headers.get("origin")
        if origin is not None and urlsplit(origin).netloc != ws.headers.get("host"):
            log.warning("websocket from origin %s refused (page is %s)", origin, ws.headers.get("host"))
            state.count("rejected_logins", f"websocket from another origin ({origin}) refused")
            await ws.close(code=4403)
            return
        if not auth.has_session(ws.cookies.get(COOKIE)):
            who = _client(ws.client)
            log.warning("websocket without a valid session from %s refused", who)
            state.count("rejected_logins", f"websocket without a valid session from {who} refused")
            await ws.close(code=4401)
            return
        await ws.accept()
        loop = asyncio.get_running_loop()
        changed = asyncio.Event()

        frames_changed = asyncio.Event()
        acked = {"update": asyncio.Event(), "frame": asyncio.Event()}
        for ev in acked.values():
            ev.set()
        lock = asyncio.Lock()  # one message at a time on the socket, from three tasks

        def wake() -> None:
            loop.call_soon_threadsafe(changed.set)
            loop.call_soon_threadsafe(frames_changed.set)

        state.add_listener(wake)
        tasks = [
            asyncio.create_task(_push(ws, changed, acked["update"], lock)),
            asyncio.create_task(_push_frames(ws, frames_changed, acked["frame"], lock)),
        ]
        try:
            while True:
                message = await ws.receive()
                if message["type"] == "websocket.disconnect":
                    break
                text = message.get("text")
                reply: dict[str, Any] | None
                if text is None:
                    reply = _malformed(_client(ws.client), "binary messages are not accepted; send JSON text")
                else:
                    reply = await _handle(text, _client(ws.client), acked)
                if reply is not None:
                    async with lock:
                        await ws.send_text(json.dumps(reply))
        except (WebSocketDisconnect, RuntimeError):
            pass
        finally:
            state.remove_listener(wake)
            for t in tasks:
                t.cancel()
            for t in tasks:
                with contextlib.suppress(asyncio.CancelledError, Exception):
                    await t

    async def _push(ws: WebSocket, changed: asyncio.Event, acked: asyncio.Event, lock: asyncio.Lock) -> None:
        """One update in flight: the next goes when the page has acked the last, with
        everything that changed meanwhile. The first change goes out at once, more
        within min_interval wait and go as one."""
        since = 0
        last = 0.0
        while True:
            await acked.wait()
            rev, delta = state.delta(since)
            if since == 0 or delta["robots"] or "security" in delta or timeline is not None:
                acked.clear()
                async with lock:
                    await ws.send_text(json.dumps(_update(rev, delta)))
                last = time.monotonic()
            since = rev
            await changed.wait()
            changed.clear()
            gap = min_interval - (time.monotonic() - last)
            if gap > 0:
                await asyncio.sleep(gap)

    async def _push_frames(ws: WebSocket, changed: asyncio.Event, acked: asyncio.Event, lock: asyncio.Lock) -> None:
        """The newest frame of each robot whose camera moved, as one batch; the next batch
        once the page acks the last frame of this one."""
        since = 0
        while True:
            await acked.wait()
            rev, frames = state.frames(since)
            for i, (robot, meta, jpeg) in enumerate(frames):
                acked.clear()
                header = json.dumps({"type": "frame", "robot": robot, "rev": rev, "last": i == len(frames) - 1, **meta})
                async with lock:
                    await ws.send_bytes(len(header).to_bytes(4, "big") + header.encode() + jpeg)
            since = rev
            await changed.wait()
            changed.clear()

    async def _handle(text: str, who: str, acked: dict[str, asyncio.Event]) -> dict[str, Any] | None:
        try:
            msg = parse(text)
        except ProtocolError as exc:
            log.warning("malformed message from %s: %s", who, exc)
            state.count("malformed_messages", f"malformed message from {who}: {exc}")
            return {"type": "error", "message": str(exc)}
        if isinstance(msg, AckIn):
            acked[msg.what].set()
            return None
        if isinstance(msg, CommandIn):
            return await _command(msg, who)
        if timeline is None:
            return _malformed(who, f"{msg.type}: only a replay has a timeline")
        if isinstance(msg, SeekIn):
            timeline.seek(msg.t)
        elif isinstance(msg, PlayIn):
            timeline.play(msg.speed)
        return {"type": "ack", "what": msg.type}

    def _malformed(who: str, why: str) -> dict[str, Any]:
        log.warning("refused message from %s: %s", who, why)
        state.count("malformed_messages", f"refused message from {who}: {why}")
        return {"type": "error", "message": why}

    async def _command(msg: CommandIn, who: str) -> dict[str, Any]:
        if sender is None:
            return _malformed(who, "a replay sends no commands to any robot")
        if msg.robot not in state.robots:
            return _malformed(who, f"robot {msg.robot!r} is not followed here ({', '.join(state.robots)})")
        rec = state.command_sent(msg.robot, msg.command, msg.reason, time.time(), msg.id)
        why = await asyncio.to_thread(sender.send, msg.robot, msg.command, msg.reason)
        if why is not None:
            state.command_undelivered(msg.robot, rec, why, time.time())
            return {"type": "error", "message": f"{msg.command} for {msg.robot}: {why}", "id": msg.id}
        log.info("%s sent %s to %s", who, msg.command, msg.robot)
        return {"type": "ack", "what": "command", "id": msg.id, "command_id": rec.id}

    @contextlib.asynccontextmanager
    async def lifespan(_app: Starlette) -> AsyncIterator[None]:
        async def ticker() -> None:
            while True:
                await asyncio.sleep(0.1)
                if tick is not None:
                    try:
                        await asyncio.to_thread(tick, time.time())
                    except Exception:
                        log.exception("console tick failed")

        task = asyncio.create_task(ticker())
        try:
            yield
        finally:
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await task

    routes = [
        Route("/", index),
        Route("/login", login, methods=["POST"]),
        Route("/api/state", api_state),
        WebSocketRoute("/ws", ws_endpoint),
        Mount("/static", StaticFiles(directory=STATIC), name="static"),
    ]
    app = Starlette(routes=routes, lifespan=lifespan)
    app.add_middleware(HostCheck, state=state, allowed=allowed_hosts or ["*"])
    return app
