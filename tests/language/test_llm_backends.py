"""The chat backends: choosing one, a broken GGUF file, the HTTP backend against a local
server, and (with ADVERBNAV_TEST_GGUF) a real llama.cpp server."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import urllib.request

import pytest

from adverbnav.errors import ConfigError, DependencyNotInstalled, LLMError, ModelError
from adverbnav.language.llm import (
    LLMParser,
    LLMSettings,
    OpenAIChatBackend,
    make_backend,
    messages_for,
)
from tests.language.llm_helpers import (
    DEMO,
    GOLD,
    ChatServer,
    chat_reply,
    free_port,
)


def test_backend_selection_and_configuration_errors(tmp_path):
    with pytest.raises(ConfigError, match="needs a model"):
        make_backend(LLMSettings())
    with pytest.raises(ModelError, match="does not exist"):
        make_backend(LLMSettings(model=str(tmp_path / "missing.gguf")))
    with pytest.raises(ConfigError, match="not an http"):
        OpenAIChatBackend(LLMSettings(url="localhost:8080"))
    assert (
        OpenAIChatBackend(LLMSettings(url="http://h:1/v1")).url == "http://h:1/v1/chat/completions"
    )
    assert OpenAIChatBackend(LLMSettings(url="http://h:1")).url == "http://h:1/v1/chat/completions"


def test_a_file_that_is_not_gguf_is_a_model_error(tmp_path):
    fake = tmp_path / "model.gguf"
    fake.write_bytes(b"not a model" * 100)
    try:
        make_backend(LLMSettings(model=str(fake)))
    except DependencyNotInstalled:
        pytest.skip("llama-cpp-python is not installed (the 'llm' extra)")
    except ModelError as exc:
        assert "cannot be loaded" in str(exc)
    else:
        pytest.fail("a broken GGUF file loaded")


# -- the HTTP backend against a local server ----------------------------------------------------


def test_http_backend_retries_a_server_error_and_sends_the_key(monkeypatch):
    monkeypatch.setenv("ADVERBNAV_LLM_API_KEY", "sk-test")
    answer = "* asphalt road: briskly\n* asphalt road: slow down\n* sandy road\n# parked car\n# animal sculpture"
    with ChatServer([(503, {"error": "busy"}), (200, chat_reply(answer))]) as server:
        settings = LLMSettings(url=server.url, model="qwen", timeout_s=5, retries=2)
        result = LLMParser(OpenAIChatBackend(settings)).parse_detailed(DEMO)
    assert result.source == "llm" and result.plan == GOLD[DEMO]
    assert len(server.requests) == 2
    first = server.requests[0]
    assert first["path"] == "/v1/chat/completions" and first["auth"] == "Bearer sk-test"
    assert first["body"]["model"] == "qwen" and first["body"]["temperature"] == 0.0


def test_http_backend_tries_each_schema_format_then_none():
    good = json.dumps({"legs": [{"terrain": ["grass"], "speed": 2.0, "adverb": "moderately"}]})
    # llama-cpp-python's server answers a response_format it does not know with HTTP 500
    invalid = (500, {"error": {"message": "body.response_format.type: 'text' or 'json_object'"}})
    replies = [
        invalid,
        (422, {"detail": "bad type"}),
        (200, chat_reply(good)),
        (200, chat_reply(good)),
    ]
    with ChatServer(replies) as server:
        backend = OpenAIChatBackend(LLMSettings(url=server.url, timeout_s=5))
        parser = LLMParser(backend, prompt="json")
        plan = parser.parse("Drive moderately on the grass.")
        parser.parse("Drive moderately on the grass.")
    assert plan.legs[0].terrain == ["grass"] and plan.legs[0].speed == 2.0
    sent = [r["body"].get("response_format", {}).get("type") for r in server.requests]
    assert sent == ["json_schema", "json_object", None, None]


def test_http_backend_bad_key_names_the_variable():
    with ChatServer([(401, {"error": "invalid key"})]) as server:
        backend = OpenAIChatBackend(LLMSettings(url=server.url, api_key_env="MY_KEY", timeout_s=5))
        with pytest.raises(LLMError, match="set MY_KEY"):
            backend.complete(messages_for(DEMO))


def test_http_backend_non_json_reply_is_an_llm_error():
    with ChatServer([(200, b"<html>proxy</html>")]) as server:
        backend = OpenAIChatBackend(LLMSettings(url=server.url, timeout_s=5))
        with pytest.raises(LLMError, match="did not answer with JSON"):
            backend.complete(messages_for(DEMO))


def test_unreachable_server_falls_back_after_retries():
    url = f"http://127.0.0.1:{free_port()}/v1"
    backend = OpenAIChatBackend(LLMSettings(url=url, timeout_s=2, retries=1))
    result = LLMParser(backend).parse_detailed(DEMO)
    assert result.source == "rules" and "cannot be reached after 2 attempts" in result.reason


# -- a real model behind llama.cpp's OpenAI-compatible server -----------------------------------

GGUF = os.environ.get("ADVERBNAV_TEST_GGUF")


@pytest.fixture(scope="module")
def llama_server():
    port = free_port()
    log = open(os.devnull, "wb")  # noqa: SIM115 - closed below, after the server stops
    server = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "llama_cpp.server",
            "--model",
            GGUF,
            "--host",
            "127.0.0.1",
            "--port",
            str(port),
            "--n_ctx",
            "2048",
        ],
        stdout=log,
        stderr=log,
    )
    url = f"http://127.0.0.1:{port}/v1"
    try:
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline:
            if server.poll() is not None:
                pytest.fail(f"llama_cpp.server exited with status {server.returncode}")
            try:
                urllib.request.urlopen(url + "/models", timeout=2).close()
                break
            except OSError:
                time.sleep(0.5)
        else:
            pytest.fail("llama_cpp.server did not start within 180 s")
        yield url
    finally:
        server.terminate()
        server.wait(timeout=30)
        log.close()


@pytest.mark.slow
@pytest.mark.skipif(not GGUF, reason="set ADVERBNAV_TEST_GGUF to a .gguf model to run")
@pytest.mark.parametrize("prompt", ["paper", "json"])
def test_real_llama_cpp_server_through_http(llama_server, prompt):
    texts = [
        DEMO,
        "Drive slowly on the dirt road until you see the red barn.",
        "Take the sandy road and stop at the blue tent.",
    ]
    settings = LLMSettings(url=llama_server, model="local", prompt=prompt, timeout_s=600)
    parser = LLMParser(OpenAIChatBackend(settings), prompt=prompt)
    results = [parser.parse_detailed(text) for text in texts]
    assert sum(r.source == "llm" for r in results) >= 2, [r.reason for r in results]
    if prompt == "paper":  # the small models checked here are right on these in paper style
        exact = sum(r.plan == GOLD[t] for r, t in zip(results, texts, strict=True))
        assert exact >= 2, [r.answers for r in results]
