"""The LLM parser: answer parsers on recorded real model answers, retry and fallback, the HTTP
backend against a local HTTP server, and (with ADVERBNAV_TEST_GGUF) a real llama.cpp server."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest

from adverbnav.errors import ConfigError, DependencyNotInstalled, LLMError, ModelError
from adverbnav.language.adverbs import SpeedLexicon, load_speed_config
from adverbnav.language.llm import (
    LLMFallbackWarning,
    LLMParser,
    LLMSettings,
    OpenAIChatBackend,
    answer_schema,
    make_backend,
    messages_for,
    parse_json_answer,
    parse_paper_answer,
)
from adverbnav.plan import Plan

TESTS = Path(__file__).resolve().parents[1]
RECORDED = TESTS / "data" / "llm"
GOLD = {}
for _line in (TESTS / "language" / "gold_plans.jsonl").read_text(encoding="utf-8").splitlines():
    if _line.strip():
        _item = json.loads(_line)
        GOLD[_item["text"]] = Plan.from_dict(_item["plan"])
DEMO = next(iter(GOLD))


def recorded(prompt: str) -> list[dict]:
    rows = []
    for path in sorted(RECORDED.glob(f"*_{prompt}.jsonl")):
        rows += [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line]
    return rows


class Replay:
    """A chat backend that gives recorded answers in order (a test backend takes a function)."""

    name = "replay"

    def __init__(self, answers):
        self.answers = list(answers)
        self.calls: list[list[dict]] = []

    def complete(self, messages, json_schema=None):
        self.calls.append(messages)
        answer = self.answers.pop(0)
        if isinstance(answer, Exception):
            raise answer
        return answer

    def close(self):
        pass


# -- the paper's answer format ------------------------------------------------------------------


def test_paper_answer_of_the_demo_instruction():
    answer = "* asphalt road: briskly\n* asphalt road: slow down\n* sandy road: none\n# parked car\n# animal sculpture"
    assert parse_paper_answer(answer) == GOLD[DEMO]


def test_paper_answer_lines_may_interleave_and_carry_over():
    answer = "- * gravel road: fast\n# water tower\n* none: slow down\n"
    plan = parse_paper_answer(answer)
    assert [leg.terrain for leg in plan.legs] == [["gravel road"], ["gravel road"]]
    assert [leg.speed for leg in plan.legs] == [3.0, 1.5]
    assert [leg.until for leg in plan.legs] == ["water tower", None]


def test_paper_answer_alternatives_avoid_and_numbers():
    answer = "* the asphalt road or gravel shoulder: 5 km/h\n! mud, tall grass\n# red barn"
    (leg,) = parse_paper_answer(answer).legs
    assert leg.terrain == ["asphalt road", "gravel shoulder"]
    assert leg.avoid == ["mud", "tall grass"]
    assert leg.speed == pytest.approx(5 / 3.6, abs=0.01) and leg.adverb is None
    assert leg.until == "red barn"


def test_paper_answer_uses_the_robots_speed_tiers(tmp_path):
    config = tmp_path / "speeds.toml"
    config.write_text("cruise = 1.0\n[tiers]\nslow = 0.5\nvery_slow = 0.2\n")
    lexicon = SpeedLexicon(load_speed_config(config))
    plan = parse_paper_answer("* dirt road: slowly\n* dirt road: none", lexicon)
    assert [leg.speed for leg in plan.legs] == [0.5, 0.5]
    assert parse_paper_answer("* dirt road: none", lexicon).legs[0].speed == 1.0


def test_more_landmarks_than_legs_add_carried_over_legs():
    plan = parse_paper_answer("* grass: gently\n# fallen tree\n# blue tent")
    assert [leg.until for leg in plan.legs] == ["fallen tree", "blue tent"]
    assert plan.legs[1].terrain == ["grass"] and plan.legs[1].speed == 1.5


def test_avoid_only_answer_stop_lines_and_avoiding_the_preferred_terrain():
    (leg,) = parse_paper_answer("! mud\n! tall grass").legs
    assert leg.terrain == [] and leg.avoid == ["mud", "tall grass"] and leg.speed == 3.0
    (leg,) = parse_paper_answer("* tall grass: cautiously\n# fence\n# stop").legs
    assert leg.until == "fence" and leg.speed == 1.5
    first, second = parse_paper_answer(
        "* concrete road\n# stop sign\n* asphalt road: speed up\n! asphalt road"
    ).legs
    assert second.terrain == ["asphalt road"] and second.avoid == []


@pytest.mark.parametrize("answer", ["", "Sure! Here is the plan.", "terrain: grass"])
def test_paper_answer_without_marked_lines_is_an_llm_error(answer):
    with pytest.raises(LLMError, match="no line starting with"):
        parse_paper_answer(answer)


# -- the JSON answer format ---------------------------------------------------------------------


def test_json_answer_in_a_code_fence_with_lexicon_speeds():
    legs = [
        {
            "terrain": ["road"],
            "speed": 5.0,
            "adverb": "at five kilometers per hour",
            "until": "gate",
        },
        {
            "terrain": ["dirt road"],
            "avoid": [],
            "speed": 9.0,
            "adverb": "slowly",
            "until": "red barn",
        },
        {"terrain": ["dirt road"], "avoid": [], "speed": 2.5, "adverb": None, "until": None},
    ]
    plan = parse_json_answer("Here you go:\n```json\n" + json.dumps({"legs": legs}) + "\n```")
    assert [leg.speed for leg in plan.legs] == [1.389, 1.5, 2.5]
    assert plan.legs[0].adverb is None


@pytest.mark.parametrize(
    ("answer", "message"),
    [
        ("no json here", "no JSON"),
        ('{"legs": [{"terrain": ["grass"], "speed": 1.0', "not valid JSON"),
        ('{"route": []}', "no 'legs'"),
        ('{"legs": [{"terrain": ["grass"], "speed": -1}]}', "speed"),
    ],
)
def test_bad_json_answers_are_llm_errors(answer, message):
    with pytest.raises(LLMError, match=message):
        parse_json_answer(answer)


def test_json_prompt_carries_the_plan_schema():
    system = messages_for(DEMO, "json")[0]["content"]
    assert json.dumps(answer_schema(), separators=(",", ":")) in system
    leg = answer_schema()["$defs"]["Leg"]
    assert set(leg["required"]) == {"terrain", "avoid", "speed", "adverb", "until", "turn"}
    assert "warnings" not in answer_schema()["properties"]
    with pytest.raises(ConfigError, match="prompt style"):
        messages_for(DEMO, "yaml")


def test_paper_prompt_examples_are_not_in_the_gold_set():
    messages = messages_for(DEMO, "paper")
    shots = [m["content"] for m in messages[1:-1] if m["role"] == "user"]
    assert len(shots) >= 3 and not set(shots) & set(GOLD)
    assert messages[-1] == {"role": "user", "content": DEMO}


# -- recorded real answers ----------------------------------------------------------------------


@pytest.mark.parametrize(("prompt", "at_least"), [("paper", 30), ("json", 10)])
def test_recorded_answers_replayed_through_the_parser(prompt, at_least):
    """Every recorded answer gives the same source and plan quality as when it was recorded,
    unless the safety rules refuse it (then it was wrong, and the rules parser is right)."""
    rows = recorded(prompt)
    assert len(rows) >= at_least, f"too few recorded {prompt} answers under {RECORDED}"
    for row in rows:
        parser = LLMParser(Replay(row["answers"]), prompt=prompt)
        result = parser.parse_detailed(row["text"])
        exact = result.plan.legs == GOLD[row["text"]].legs
        if result.source != row["source"]:
            # the safety rules refused a recorded answer that was wrong; the rules parser's
            # plan took its place
            assert (row["source"], row["exact"], result.source) == ("llm", False, "rules")
            assert exact, row["text"]
            continue
        assert result.answers == tuple(row["answers"][: len(result.answers)])
        assert exact or not row["exact"], row["text"]  # the safety rules may only mend a plan
    assert any(row["exact"] for row in rows)


# -- retry and fallback -------------------------------------------------------------------------


def test_an_unusable_answer_is_retried_once_with_the_error():
    backend = Replay(["I think you should drive.", "* dirt road: slowly\n# red barn"])
    result = LLMParser(backend).parse_detailed(
        "Drive slowly on the dirt road until you see the red barn."
    )
    assert result.source == "llm" and len(result.answers) == 2
    retry = backend.calls[1]
    assert retry[-2] == {"role": "assistant", "content": "I think you should drive."}
    assert "cannot be used" in retry[-1]["content"] and "'*'" in retry[-1]["content"]


def test_two_unusable_answers_fall_back_to_the_rules_parser_with_a_warning():
    parser = LLMParser(Replay(["no idea", "still no idea"]))
    with pytest.warns(LLMFallbackWarning, match="could not be used"):
        plan = parser.parse(DEMO)
    assert plan == GOLD[DEMO]


@pytest.mark.parametrize(
    "error", [LLMError("server down"), RuntimeError("segfault-ish"), KeyError("x")]
)
def test_a_failing_backend_never_crashes_the_parser(error):
    result = LLMParser(Replay([error])).parse_detailed(DEMO)
    assert result.source == "rules" and result.plan == GOLD[DEMO]
    assert result.reason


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


class _Server:
    """A local OpenAI-style endpoint that replays scripted (status, body) replies."""

    def __init__(self, replies):
        self.replies = list(replies)
        self.requests: list[dict] = []
        owner = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self):
                length = int(self.headers["Content-Length"])
                owner.requests.append(
                    {
                        "path": self.path,
                        "auth": self.headers.get("Authorization"),
                        "body": json.loads(self.rfile.read(length)),
                    }
                )
                status, body = owner.replies.pop(0)
                data = json.dumps(body).encode() if not isinstance(body, bytes) else body
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)

            def log_message(self, *args):
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.httpd.shutdown()
        self.httpd.server_close()


def _chat(content: str) -> dict:
    return {"choices": [{"message": {"role": "assistant", "content": content}}]}


def test_http_backend_retries_a_server_error_and_sends_the_key(monkeypatch):
    monkeypatch.setenv("ADVERBNAV_LLM_API_KEY", "sk-test")
    answer = "* asphalt road: briskly\n* asphalt road: slow down\n* sandy road\n# parked car\n# animal sculpture"
    with _Server([(503, {"error": "busy"}), (200, _chat(answer))]) as server:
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
    replies = [invalid, (422, {"detail": "bad type"}), (200, _chat(good)), (200, _chat(good))]
    with _Server(replies) as server:
        backend = OpenAIChatBackend(LLMSettings(url=server.url, timeout_s=5))
        parser = LLMParser(backend, prompt="json")
        plan = parser.parse("Drive moderately on the grass.")
        parser.parse("Drive moderately on the grass.")
    assert plan.legs[0].terrain == ["grass"] and plan.legs[0].speed == 2.0
    sent = [r["body"].get("response_format", {}).get("type") for r in server.requests]
    assert sent == ["json_schema", "json_object", None, None]


def test_http_backend_bad_key_names_the_variable():
    with _Server([(401, {"error": "invalid key"})]) as server:
        backend = OpenAIChatBackend(LLMSettings(url=server.url, api_key_env="MY_KEY", timeout_s=5))
        with pytest.raises(LLMError, match="set MY_KEY"):
            backend.complete(messages_for(DEMO))


def test_http_backend_non_json_reply_is_an_llm_error():
    with _Server([(200, b"<html>proxy</html>")]) as server:
        backend = OpenAIChatBackend(LLMSettings(url=server.url, timeout_s=5))
        with pytest.raises(LLMError, match="did not answer with JSON"):
            backend.complete(messages_for(DEMO))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_unreachable_server_falls_back_after_retries():
    url = f"http://127.0.0.1:{_free_port()}/v1"
    backend = OpenAIChatBackend(LLMSettings(url=url, timeout_s=2, retries=1))
    result = LLMParser(backend).parse_detailed(DEMO)
    assert result.source == "rules" and "cannot be reached after 2 attempts" in result.reason


def test_cli_llm_parser_falls_back_with_a_warning_line():
    url = f"http://127.0.0.1:{_free_port()}/v1"
    out = subprocess.run(
        [sys.executable, "-m", "adverbnav", "parse", "--parser", "llm", "--llm-url", url, DEMO],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    assert Plan.from_json(out.stdout) == GOLD[DEMO]
    assert out.stderr.startswith("adverbnav: warning:") and "rules parser takes over" in out.stderr


def test_cli_parse_stdin_with_the_llm_one_plan_per_line():
    answers = ["* dirt road: slowly\n# red barn", "I cannot help with that.", "no plan"]
    with _Server([(200, _chat(a)) for a in answers]) as server:
        out = subprocess.run(
            [
                sys.executable,
                "-m",
                "adverbnav",
                "parse",
                "-",
                "--parser",
                "llm",
                "--llm-url",
                server.url,
            ],
            input="Drive slowly on the dirt road until you see the red barn.\nhello there\n",
            capture_output=True,
            text=True,
            timeout=120,
        )
    assert out.returncode == 2, out.stderr  # a line failed: reported after every line
    first, second = (json.loads(line) for line in out.stdout.strip().splitlines())
    assert (
        Plan.from_dict(first) == GOLD["Drive slowly on the dirt road until you see the red barn."]
    )
    assert "error" in second  # the LLM failed twice, then the rules parser found nothing
    assert len(server.requests) == 3 and "rules parser takes over" in out.stderr


def test_cli_llm_parser_without_a_model_exits_2():
    out = subprocess.run(
        [sys.executable, "-m", "adverbnav", "parse", "--parser", "llm", DEMO],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2 and "--llm-model" in out.stderr and "Traceback" not in out.stderr


# -- a real model behind llama.cpp's OpenAI-compatible server -----------------------------------

GGUF = os.environ.get("ADVERBNAV_TEST_GGUF")


@pytest.fixture(scope="module")
def llama_server():
    port = _free_port()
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
