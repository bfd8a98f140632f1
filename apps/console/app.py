"""Runs the console: the state, its source (the live bus or a recording) and the web
server, with ``run_live`` / ``run_replay`` for ``medgest console`` and ``ConsoleServer``
for tests and the benchmark (a uvicorn server on a socket bound beforehand, so a
port in use is a one-line error, in a thread of its own or the caller's)."""

from __future__ import annotations

import logging
import socket
import ssl
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import uvicorn

from apps.console.auth import Auth, new_token
from apps.console.live import LiveBus
from apps.console.model import ConsoleState
from apps.console.replay import Entry, Replay
from apps.console.server import Sender, Timeline, make_app
from apps.console.settings import ConsoleSettings
from common.bus import Bus, TransportConfig

log = logging.getLogger(__name__)


def jpeg(image: np.ndarray, quality: int = 70, max_width: int = 0) -> bytes:
    """JPEG of an RGB frame; wider than ``max_width`` (> 0), every n-th pixel first (a preview)."""
    import imageio.v3 as iio

    if max_width > 0 and image.shape[1] > max_width:
        step = -(-image.shape[1] // max_width)
        image = np.ascontiguousarray(image[::step, ::step])
    return bytes(iio.imwrite("<bytes>", image, extension=".jpeg", quality=quality))


def make_tick(state: ConsoleState, camera_fps: float, camera_width: int = 0) -> Callable[[float], None]:
    """What runs every 0.1 s: overdue commands, and the newest camera frames at camera_fps."""
    last = [0.0]

    def encode(image: np.ndarray) -> bytes:
        return jpeg(image, max_width=camera_width)

    def tick(now: float) -> None:
        state.tick(now)
        if now - last[0] >= 1.0 / camera_fps and state.encode_frames(encode, now):
            last[0] = now

    return tick


def bind(settings: ConsoleSettings) -> socket.socket:
    """The listening socket (OSError with the reason when the address cannot be had)."""
    family = socket.AF_INET6 if ":" in settings.host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((settings.host, settings.port))
    except OSError:
        sock.close()
        raise
    sock.listen(128)  # from here a browser's connection waits for the server instead of being refused
    sock.set_inheritable(True)
    return sock


class ConsoleServer:
    """The web server of one console; ``serve()`` blocks, ``start()`` runs it in a thread."""

    def __init__(
        self,
        settings: ConsoleSettings,
        state: ConsoleState,
        auth: Auth,
        sender: Sender | None = None,
        timeline: Timeline | None = None,
        sock: socket.socket | None = None,
    ):
        self.settings = settings
        self.sock = sock if sock is not None else bind(settings)
        self.port = self.sock.getsockname()[1]
        app = make_app(
            state,
            auth,
            sender=sender,
            timeline=timeline,
            max_update_hz=settings.max_update_hz,
            tick=make_tick(state, settings.camera_fps, settings.camera_width),
            allowed_hosts=settings.allowed_hosts,
        )
        tls: dict[str, Any] = {}
        if settings.tls_cert is not None:
            tls = {"ssl_certfile": str(settings.tls_cert), "ssl_keyfile": str(settings.tls_key)}
            if settings.tls_ca is not None:
                tls.update(ssl_ca_certs=str(settings.tls_ca), ssl_cert_reqs=ssl.CERT_REQUIRED)
        config = uvicorn.Config(
            app, log_level="warning", ws="websockets-sansio", lifespan="on", access_log=False, **tls
        )
        self.server = uvicorn.Server(config)
        self._thread: threading.Thread | None = None

    @property
    def url(self) -> str:
        host = f"[{self.settings.host}]" if ":" in self.settings.host else self.settings.host
        return f"{'https' if self.settings.tls else 'http'}://{host}:{self.port}/"

    def serve(self) -> None:
        self.server.run(sockets=[self.sock])

    def start(self, timeout: float = 10.0) -> ConsoleServer:
        self._thread = threading.Thread(target=self.serve, name="console-web", daemon=True)
        self._thread.start()
        deadline = time.monotonic() + timeout
        while not self.server.started and time.monotonic() < deadline and self._thread.is_alive():
            time.sleep(0.02)
        if not self.server.started:
            raise RuntimeError("the console's web server did not start")
        return self

    def stop(self) -> None:
        self.server.should_exit = True
        if self._thread is not None:
            self._thread.join(10.0)
        self.sock.close()


def auth_for(settings: ConsoleSettings) -> tuple[Auth, bool]:
    """The page's Auth, and whether its token was made here (then it is printed)."""
    if settings.token:
        return Auth(settings.token), False
    if settings.needs_token:
        return Auth(new_token()), True
    return Auth(""), False


def announce(server: ConsoleServer, auth: Auth, made: bool, say: Callable[[str], None]) -> None:
    say(f"medgest console: {server.url}")
    if made:
        say(f"token (give it to the page, or open {server.url}?token={auth.token}): {auth.token}")


def run_live(
    settings: ConsoleSettings, transport: TransportConfig, robots: list[str], say: Callable[[str], None]
) -> None:
    state = ConsoleState(robots, settings.max_rows, settings.command_timeout_s)
    auth, made = auth_for(settings)
    sock = bind(settings)  # first: a port in use fails before the bus opens
    try:
        with Bus(transport, "console") as bus:
            for robot in robots:  # one token per robot followed: the ACL lets a console announce only those
                bus.announce(robot)
            live = LiveBus(bus, state, settings.camera_fps).start()
            try:
                server = ConsoleServer(settings, state, auth, sender=live, sock=sock)
                announce(server, auth, made, say)
                server.serve()
            finally:
                live.close()
    finally:
        sock.close()


def run_replay(
    settings: ConsoleSettings,
    entries: list[Entry],
    skipped: int,
    source: str,
    robots: list[str],
    say: Callable[[str], None],
) -> None:
    state = ConsoleState(robots, settings.max_rows, settings.command_timeout_s)
    replay = Replay(state, entries, source, skipped)
    auth, made = auth_for(settings)
    server = ConsoleServer(settings, state, auth, timeline=replay)
    replay.seek(replay.duration)
    announce(server, auth, made, say)
    try:
        server.serve()
    finally:
        replay.close()
        server.sock.close()
