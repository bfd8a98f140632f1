"""The paper's method as a backend: an LLM served by Ollama, few-shot (prompt.py),
temperature 0.1, top_p 0.9, top_k 10, num_predict 1000, num_ctx 10000, no streaming,
thinking off for reasoning models. Timeouts, retries with backoff, and one-line
BackendErrors when the server is unreachable or lacks the model."""

from __future__ import annotations

import ipaddress
import logging
import os
import time
from collections.abc import Sequence
from urllib.parse import urlsplit

from services.gsd import prompt
from services.gsd.backend import BackendError, Prediction

log = logging.getLogger(__name__)

OPTIONS = {"temperature": 0.1, "top_p": 0.9, "top_k": 10, "num_predict": 1000, "num_ctx": 10000}
DEFAULT_HOST = "http://127.0.0.1:11434"


def resolve_host(host: str | None) -> str:
    return host or os.environ.get("OLLAMA_HOST") or DEFAULT_HOST


def check_egress(host: str, allow: Sequence[str] = ()) -> None:
    """Clinical text may go only to this machine, to a site host named in ``allow`` (a
    name, an address or a network such as 10.0.0.0/24), or over TLS (https) to a named
    host; anything else is a ValueError, one line."""
    url = urlsplit(host if "://" in host else f"http://{host}")
    name = (url.hostname or "").lower()
    if not name:
        raise ValueError(f"Ollama host {host!r} has no host name")
    try:
        addr = ipaddress.ip_address(name)
    except ValueError:
        addr = None
    if name == "localhost" or (addr is not None and addr.is_loopback):
        return
    for entry in allow:
        entry = entry.strip().lower()
        if entry == name:
            return
        if addr is not None:
            try:
                if addr in ipaddress.ip_network(entry, strict=False):
                    return
            except ValueError:
                continue
    if url.scheme == "https" and addr is None:
        return
    raise ValueError(
        f"Ollama host {host!r} is not on this machine, not in ollama_allow and not https to a named host: "
        "sentence text would leave the site (add the site's LLM host to ollama_allow)"
    )


class OllamaBackend:
    name = "ollama"

    def __init__(
        self,
        model: str = "qwen3:8b",
        host: str | None = None,
        timeout_s: float = 30.0,
        retries: int = 2,
        think: bool = False,
        backoff_s: float = 0.25,
        allow: Sequence[str] = (),
    ):
        import ollama

        self._ollama = ollama
        self.model = model
        self.host = resolve_host(host)
        check_egress(self.host, allow)
        self.retries, self.backoff_s, self.think = retries, backoff_s, think
        self._send_think = True  #: cleared when the model says it cannot think at all
        self._client = ollama.Client(host=self.host, timeout=timeout_s)
        self._system = prompt.system_prompt()

    # -- health ----------------------------------------------------------------
    def available(self) -> bool:
        """True when the server answers /api/tags and lists the model."""
        try:
            names = {m.model for m in self._client.list().models}
        except Exception as exc:
            log.debug("ollama at %s not available: %s", self.host, exc)
            return False
        return self.model in names or f"{self.model}:latest" in names

    # -- classify --------------------------------------------------------------
    def ask(self, text: str) -> str:
        """The model's raw answer for ``text`` (BackendError when it cannot be had)."""
        messages = [{"role": "system", "content": self._system}, {"role": "user", "content": prompt.user_prompt(text)}]
        last, attempt = "", 0
        while attempt <= self.retries:
            if attempt:
                time.sleep(self.backoff_s * 2 ** (attempt - 1))
            attempt += 1
            try:
                think = self.think if self._send_think else None  # None: the option is not sent
                resp = self._client.chat(
                    model=self.model, messages=messages, stream=False, options=OPTIONS, think=think
                )
                return resp.message.content or ""
            except ConnectionError:
                last = f"Ollama server at {self.host} is unreachable (is `ollama serve` running there?)"
            except self._ollama.ResponseError as exc:
                msg = str(exc.error).lower()
                if exc.status_code == 404 or "not found" in msg:
                    raise BackendError(
                        f"model {self.model!r} is not on the Ollama server at {self.host} (ollama pull {self.model})"
                    ) from None
                if "think" in msg and self._send_think:
                    log.info("model %s does not take the think option; sending none", self.model)
                    self._send_think = False
                    attempt -= 1  # not a failed attempt: the same request without the option
                    continue
                last = f"Ollama server at {self.host} answered {exc.status_code}: {exc.error}"
                if exc.status_code < 500:
                    break
            except Exception as exc:
                last = f"Ollama request to {self.host} failed: {type(exc).__name__}: {exc}"
            log.warning("ollama attempt %d/%d: %s", attempt, self.retries + 1, last)
        raise BackendError(last)

    def classify(self, text: str, context: str = "") -> Prediction:
        """The paper's prompt sees one sentence: ``context`` is not sent."""
        label = prompt.parse(self.ask(text))
        # the LLM gives no probability: 1.0 means it answered on-label, 0.0 that it did not
        reason = "" if label != "UNKNOWN" else "the LLM answered off-label"
        return Prediction(label, 1.0 if label != "UNKNOWN" else 0.0, self.name, self.model, reason)


def from_settings(settings) -> OllamaBackend:
    return OllamaBackend(
        model=settings.ollama_model,
        host=settings.ollama_host,
        timeout_s=settings.ollama_timeout_s,
        retries=settings.ollama_retries,
        think=settings.ollama_think,
        allow=settings.ollama_allow,
    )
