"""The LLM parser: recorded real model answers replayed through it, retry and fallback, and
the CLI with an LLM that cannot be reached."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from adverbnav.errors import LLMError
from adverbnav.language.llm import (
    LLMFallbackWarning,
    LLMParser,
)
from adverbnav.plan import Plan
from tests.language.llm_helpers import (
    DEMO,
    GOLD,
    RECORDED,
    ChatServer,
    Replay,
    chat_reply,
    free_port,
    recorded,
)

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


def test_cli_llm_parser_falls_back_with_a_warning_line():
    url = f"http://127.0.0.1:{free_port()}/v1"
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
    with ChatServer([(200, chat_reply(a)) for a in answers]) as server:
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
