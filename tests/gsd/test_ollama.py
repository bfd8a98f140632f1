"""The ollama backend against a server speaking Ollama's wire format: the fake in
tests/gsd/fake_ollama.py, or a real server when OLLAMA_HOST is set."""

from __future__ import annotations

import threading

import pytest

from services.gsd import prompt
from services.gsd.backend import LABELS, BackendError
from services.gsd.llm import OPTIONS, OllamaBackend, check_egress
from tests.conftest import free_port


def backend(ep, **kw) -> OllamaBackend:
    kw.setdefault("timeout_s", 120.0)
    kw.setdefault("backoff_s", 0.01)
    return OllamaBackend(model=ep.model, host=ep.host, **kw)


# -- contract: the same against the fake and a real server -------------------------
def test_server_lists_the_model(ollama_endpoint):
    assert backend(ollama_endpoint).available()
    assert not OllamaBackend(model="no-such-model:1b", host=ollama_endpoint.host).available()


def test_classify_gives_a_label_with_the_backend_and_model(ollama_endpoint):
    b = backend(ollama_endpoint)
    if ollama_endpoint.fake is not None:
        ollama_endpoint.fake.answers.append("Classification: INSTRUCTION\nReasoning: a movement.")
    p = b.classify("Take a deep breath in and hold it.")
    assert p.label in LABELS + ("UNKNOWN",)
    assert (p.backend, p.model) == ("ollama", ollama_endpoint.model)
    if ollama_endpoint.fake is not None:
        assert p.label == "INSTRUCTION" and p.confidence == 1.0


def test_missing_model_is_a_one_line_error(ollama_endpoint):
    b = OllamaBackend(model="no-such-model:1b", host=ollama_endpoint.host, retries=0)
    with pytest.raises(BackendError, match="not on the Ollama server") as exc:
        b.classify("hello")
    assert "\n" not in str(exc.value)


def test_unreachable_server_is_a_clear_error_after_retries():
    b = OllamaBackend(host=f"http://127.0.0.1:{free_port()}", retries=2, backoff_s=0.0, timeout_s=2)
    assert not b.available()
    with pytest.raises(BackendError, match="unreachable") as exc:
        b.classify("hello")
    assert "\n" not in str(exc.value)


# -- scripted: only the fake can misbehave on purpose ------------------------------
def test_request_is_the_papers_method(fake_ollama):
    fake_ollama.answers.append("Classification: CONSENT\nReasoning: asks permission.")
    p = OllamaBackend(host=fake_ollama.host).classify("May I listen to your chest?")
    assert p.label == "CONSENT"
    req = fake_ollama.requests[-1]
    assert req["model"] == "qwen3:8b" and req["stream"] is False and req["think"] is False
    assert req["options"] == OPTIONS
    assert OPTIONS == {"temperature": 0.1, "top_p": 0.9, "top_k": 10, "num_predict": 1000, "num_ctx": 10000}
    system, user = req["messages"]
    assert system["role"] == "system" and system["content"].count("Classification: ") == 11 + 1
    assert user == {"role": "user", "content": 'Sentence: "May I listen to your chest?"'}


@pytest.mark.parametrize(
    "answer, label",
    [
        ("Classification: INSTRUCTION\nReasoning: x", "INSTRUCTION"),
        ("**Classification:** [CONSENT]\n**Reasoning:** y", "CONSENT"),
        ("<think>\nmaybe Classification: CONSENT\n</think>\nClassification: NEITHER", "NEITHER"),
        ("Classification: [INSTRUCTION/CONSENT/NEITHER]", "UNKNOWN"),
        ("Classification: QUESTION\nReasoning: z", "UNKNOWN"),
        ("It is clearly an instruction.", "UNKNOWN"),
        ("", "UNKNOWN"),
    ],
)
def test_answers_are_parsed_robustly(fake_ollama, answer, label):
    fake_ollama.answers.append(answer)
    p = OllamaBackend(host=fake_ollama.host).classify("Lie back on the couch.")
    assert p.label == label
    assert p.confidence == (0.0 if label == "UNKNOWN" else 1.0)


def test_server_errors_are_retried(fake_ollama):
    fake_ollama.answers.extend(
        [(500, {"error": "busy"}), (503, {"error": "loading"}), "Classification: CONSENT\nReasoning: ok"]
    )
    p = OllamaBackend(host=fake_ollama.host, retries=2, backoff_s=0.0).classify("Can I examine you?")
    assert p.label == "CONSENT" and len(fake_ollama.requests) == 3


def test_retries_run_out_with_the_servers_reason(fake_ollama):
    fake_ollama.answers.extend([(500, {"error": "out of memory"})] * 3)
    with pytest.raises(BackendError, match="out of memory"):
        OllamaBackend(host=fake_ollama.host, retries=1, backoff_s=0.0).classify("Can I examine you?")
    assert len(fake_ollama.requests) == 2


def test_model_without_thinking_is_asked_again_without_the_option(fake_ollama):
    fake_ollama.reject_think.add("qwen3:0.6b")
    fake_ollama.answers.append("Classification: INSTRUCTION")
    b = OllamaBackend(model="qwen3:0.6b", host=fake_ollama.host, retries=0)
    assert b.classify("Cough for me.").label == "INSTRUCTION"
    assert "think" in fake_ollama.requests[0] and "think" not in fake_ollama.requests[1]


def test_a_slow_server_times_out(fake_ollama):
    fake_ollama.delay_event = threading.Event()
    with pytest.raises(BackendError, match="failed"):
        OllamaBackend(host=fake_ollama.host, timeout_s=0.3, retries=0).classify("hello")


def test_prompt_has_the_papers_eleven_examples():
    classes = [c for _, c, _ in prompt.EXAMPLES]
    assert len(classes) == 11 and classes.count("INSTRUCTION") == 4 and classes.count("CONSENT") == 4
    assert "Classification: [INSTRUCTION/CONSENT/NEITHER]" in prompt.system_prompt()


@pytest.mark.parametrize(
    "host, allow",
    [
        ("http://127.0.0.1:11434", []),
        ("localhost:11434", []),
        ("http://[::1]:11434", []),
        ("http://gpu-pc:11434", ["gpu-pc"]),
        ("http://10.0.0.7:11434", ["10.0.0.0/24"]),
        ("https://llm.clinic.example", []),
    ],
)
def test_sentence_text_goes_only_to_site_hosts(host, allow):
    check_egress(host, allow)


@pytest.mark.parametrize(
    "host, allow",
    [
        ("http://gpu-pc:11434", []),
        ("http://10.0.1.7:11434", ["10.0.0.0/24"]),
        ("https://203.0.113.9", []),  # TLS, but to a bare address no certificate names
        ("http://203.0.113.9:11434", ["not-a-network/xx"]),
    ],
)
def test_any_other_llm_host_refuses_to_start_in_one_line(host, allow):
    with pytest.raises(ValueError, match="would leave the site") as err:
        check_egress(host, allow)
    assert "\n" not in str(err.value)
    with pytest.raises(ValueError, match="ollama_allow"):
        OllamaBackend(host=host)
