"""A local HTTP server that speaks Ollama's /api/chat and /api/tags wire format,
standing in for an Ollama server in tests. Each chat answer comes from a script
(``answers``: a queue of (status, body) or content strings); without one it answers
``Classification: NEITHER``. Every request body is recorded."""

from __future__ import annotations

import json
import threading
from collections import deque
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer


class FakeOllama:
    def __init__(self, models: tuple[str, ...] = ("qwen3:8b", "qwen3:0.6b")):
        self.models = list(models)
        self.answers: deque = deque()
        self.requests: list[dict] = []
        self.reject_think: set[str] = set()  #: models that answer 400 "does not support thinking"
        self.delay_event: threading.Event | None = None  #: chat waits on this (timeouts)
        self._server = ThreadingHTTPServer(("127.0.0.1", 0), self._handler())
        self._server.daemon_threads = True
        self._thread = threading.Thread(target=self._server.serve_forever, daemon=True)

    @property
    def host(self) -> str:
        return f"http://127.0.0.1:{self._server.server_address[1]}"

    def __enter__(self) -> FakeOllama:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        if self.delay_event is not None:
            self.delay_event.set()
        self._server.shutdown()
        self._server.server_close()

    def _chat(self, body: dict) -> tuple[int, dict]:
        self.requests.append(body)
        model = body.get("model", "")
        if model not in self.models:
            return 404, {"error": f"model '{model}' not found"}
        if model in self.reject_think and "think" in body:
            return 400, {"error": f'"{model}" does not support thinking'}
        if self.delay_event is not None:
            self.delay_event.wait(10)
        item = self.answers.popleft() if self.answers else "Classification: NEITHER\nReasoning: default."
        if isinstance(item, tuple):
            return item
        return 200, {
            "model": model,
            "created_at": "2026-01-01T00:00:00Z",
            "message": {"role": "assistant", "content": item},
            "done": True,
            "done_reason": "stop",
            "total_duration": 1000,
            "eval_count": 12,
        }

    def _handler(self):
        fake = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args) -> None:  # quiet
                pass

            def _send(self, status: int, body: dict) -> None:
                data = json.dumps(body).encode()
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                try:
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def do_GET(self) -> None:
                if self.path == "/api/tags":
                    self._send(
                        200,
                        {
                            "models": [
                                {
                                    "name": m,
                                    "model": m,
                                    "modified_at": "2026-01-01T00:00:00Z",
                                    "size": 1,
                                    "digest": "0" * 64,
                                    "details": {
                                        "format": "gguf",
                                        "family": "qwen3",
                                        "parameter_size": "8B",
                                        "quantization_level": "Q4_K_M",
                                    },
                                }
                                for m in fake.models
                            ]
                        },
                    )
                else:
                    self._send(404, {"error": "not found"})

            def do_POST(self) -> None:
                n = int(self.headers.get("Content-Length", "0"))
                body = json.loads(self.rfile.read(n) or b"{}")
                if self.path == "/api/chat":
                    self._send(*fake._chat(body))
                else:
                    self._send(404, {"error": "not found"})

        return Handler
