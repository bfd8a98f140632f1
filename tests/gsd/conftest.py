"""gsd fixtures: an Ollama endpoint (a real server when OLLAMA_HOST is set, else the fake)."""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest

from tests.gsd.fake_ollama import FakeOllama

REAL_OLLAMA = os.environ.get("OLLAMA_HOST")
REAL_MODEL = os.environ.get("MEDGEST_TEST_OLLAMA_MODEL", "qwen3:8b")


class Endpoint:
    def __init__(self, host: str, model: str, fake: FakeOllama | None):
        self.host, self.model, self.fake = host, model, fake


@pytest.fixture
def ollama_endpoint() -> Iterator[Endpoint]:
    """Where the ollama tests talk to; ``fake`` is None against a real server."""
    if REAL_OLLAMA:
        yield Endpoint(REAL_OLLAMA, REAL_MODEL, None)
        return
    with FakeOllama() as fake:
        yield Endpoint(fake.host, "qwen3:8b", fake)


@pytest.fixture
def fake_ollama(ollama_endpoint: Endpoint) -> FakeOllama:
    """Only for the scripted cases (errors, retries): skipped against a real server."""
    if ollama_endpoint.fake is None:
        pytest.skip("scripted server behaviour: needs the fake, OLLAMA_HOST points at a real server")
    return ollama_endpoint.fake


@pytest.fixture(scope="session")
def embedded():
    """The committed classifier, loaded once (about a second)."""
    from services.gsd.embedded import EmbeddedBackend
    from services.gsd.model import DEFAULT_BUNDLE, Bundle

    return EmbeddedBackend(Bundle.load(DEFAULT_BUNDLE))
