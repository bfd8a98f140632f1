"""``medgest study serve DIR``: the rating page on this machine (127.0.0.1 by default).

Serves the page, ``study.json``, the clips (with byte ranges, so the browser can seek)
and two calls: GET /api/session (the active participant's trials and what is answered)
and POST /api/answer (one rating; 400 with a one-line reason if malformed). Nothing
under DIR/private is ever served: the page cannot tell which clip is which.
"""

from __future__ import annotations

import json
import logging
import re
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

from apps.study.answers import AnswerError, Study

log = logging.getLogger(__name__)
PAGE = Path(__file__).with_name("page.html")
CLIP = re.compile(r"^/clips/([0-9a-f]{12}\.mp4)$")
MAX_BODY = 4096


def handler_for(study: Study) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        server_version = "medgest-study"

        def log_message(self, fmt: str, *args: Any) -> None:
            log.debug("%s " + fmt, self.address_string(), *args)

        def _send(self, code: int, body: bytes, ctype: str, extra: dict[str, str] | None = None) -> None:
            self.send_response(code)
            self.send_header("Content-Type", ctype)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            for k, v in (extra or {}).items():
                self.send_header(k, v)
            self.end_headers()
            if self.command != "HEAD":
                self.wfile.write(body)

        def _json(self, code: int, obj: Any) -> None:
            self._send(code, json.dumps(obj).encode(), "application/json")

        def do_HEAD(self) -> None:
            self.do_GET()

        def do_GET(self) -> None:
            path = self.path.split("?", 1)[0]
            if path in ("/", "/index.html"):
                self._send(200, PAGE.read_bytes(), "text/html; charset=utf-8")
            elif path == "/api/session":
                self._json(200, study.session())
            elif m := CLIP.match(path):
                self._clip(study.root / "clips" / m.group(1))
            else:
                self._json(404, {"error": f"no such page {path}"})

        def _clip(self, f: Path) -> None:
            if not f.is_file():
                self._json(404, {"error": f"no clip {f.name}"})
                return
            data = f.read_bytes()
            rng = re.match(r"bytes=(\d*)-(\d*)$", self.headers.get("Range", ""))
            if rng and (rng.group(1) or rng.group(2)):
                if rng.group(1):
                    start = int(rng.group(1))
                    end = int(rng.group(2)) if rng.group(2) else len(data) - 1
                else:  # the last N bytes
                    start, end = max(0, len(data) - int(rng.group(2))), len(data) - 1
                end = min(end, len(data) - 1)
                if start > end:
                    self._send(416, b"", "video/mp4", {"Content-Range": f"bytes */{len(data)}"})
                    return
                extra = {"Content-Range": f"bytes {start}-{end}/{len(data)}", "Accept-Ranges": "bytes"}
                self._send(206, data[start : end + 1], "video/mp4", extra)
            else:
                self._send(200, data, "video/mp4", {"Accept-Ranges": "bytes"})

        def do_POST(self) -> None:
            if self.path != "/api/answer":
                self._json(404, {"error": f"no such call {self.path}"})
                return
            try:
                n = int(self.headers.get("Content-Length", "0"))
            except ValueError:
                n = -1
            if not 0 < n <= MAX_BODY:
                self._json(400, {"error": f"an answer is 1 to {MAX_BODY} bytes of JSON"})
                return
            try:
                data = json.loads(self.rfile.read(n))
            except (json.JSONDecodeError, UnicodeDecodeError):
                self._json(400, {"error": "an answer must be JSON"})
                log.warning("answer refused: not JSON")
                return
            try:
                self._json(200, study.answer(data))
            except AnswerError as exc:
                log.warning("answer refused: %s", exc)
                self._json(400, {"error": str(exc)})

    return Handler


class StudyServer:
    """The HTTP server for one study folder; ``with`` starts it in a thread, exit stops it."""

    def __init__(self, study: Study, host: str = "127.0.0.1", port: int = 8765):
        self.study = study
        self.httpd = ThreadingHTTPServer((host, port), handler_for(study))
        self.httpd.daemon_threads = True
        self._thread: threading.Thread | None = None

    @property
    def url(self) -> str:
        host, port = self.httpd.server_address[:2]
        return f"http://{host!s}:{port}/"

    def serve_forever(self) -> None:
        self.httpd.serve_forever()

    def __enter__(self) -> StudyServer:
        self._thread = threading.Thread(target=self.httpd.serve_forever, name="study-http", daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()
        if self._thread is not None:
            self._thread.join(timeout=5)
