"""The public language factory: parsers and transcribers built from settings, not argparse."""

from __future__ import annotations

import argparse
import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from adverbnav.errors import ConfigError
from adverbnav.language.commands import (
    add_asr_options,
    add_llm_options,
    asr_settings,
    parser_settings,
)
from adverbnav.language.factory import ParserSettings, make_parser, make_transcriber
from adverbnav.language.llm import LLMSettings
from adverbnav.language.speech import AsrSettings

PAPER = "* dirt road: slowly\n* grass: none\n# red barn"


def test_the_rules_parser_from_settings_uses_the_speed_tiers_file(tmp_path):
    config = tmp_path / "speeds.toml"
    config.write_text("cruise = 1.0\n[tiers]\nslow = 0.5\nvery_slow = 0.2\n")
    parser = make_parser(ParserSettings(speed_config=str(config)))
    plan = parser.parse("drive slowly on the dirt road")
    parser.close()
    assert plan.legs[0].terrain == ["dirt road"] and plan.legs[0].speed == 0.5
    assert make_parser().parse("drive slowly on the dirt road").legs[0].speed == 1.5


def test_the_llm_parser_from_settings_asks_the_endpoint():
    asked = []

    class Handler(BaseHTTPRequestHandler):
        def do_POST(self):
            asked.append(json.loads(self.rfile.read(int(self.headers["Content-Length"]))))
            body = {"choices": [{"message": {"role": "assistant", "content": PAPER}}]}
            data = json.dumps(body).encode()
            self.send_response(200)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

        def log_message(self, *args):
            pass

    server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        url = f"http://127.0.0.1:{server.server_address[1]}/v1"
        llm = LLMSettings(url=url, model="m", timeout_s=5, retries=0)
        parser = make_parser(ParserSettings(kind="llm", llm=llm))
        plan = parser.parse("go slowly on the dirt road, then take the grass until the red barn")
        parser.close()
    finally:
        server.shutdown()
        server.server_close()
    assert len(asked) == 1 and asked[0]["model"] == "m"
    assert [leg.terrain for leg in plan.legs] == [["dirt road"], ["grass"]]
    assert plan.legs[0].until == "red barn"  # the first landmark ends the first leg


def test_bad_settings_are_config_errors():
    with pytest.raises(ConfigError, match="parser"):
        make_parser(ParserSettings(kind="gpt"))
    with pytest.raises(ConfigError, match="beam-size"):
        make_transcriber(AsrSettings(beam_size=0))


def test_the_cli_options_map_to_the_same_settings():
    cmd = argparse.ArgumentParser()
    cmd.add_argument("--config")
    add_llm_options(cmd)
    add_asr_options(cmd)
    args = cmd.parse_args(
        ["--parser", "llm", "--llm-url", "http://127.0.0.1:1/v1", "--prompt", "json",
         "--beam-size", "2", "--no-bias"]
    )  # fmt: skip
    assert parser_settings(args) == ParserSettings(
        kind="llm", llm=LLMSettings(url="http://127.0.0.1:1/v1", prompt="json")
    )
    assert asr_settings(args) == AsrSettings(beam_size=2, vocabulary_bias=False)
    assert parser_settings(cmd.parse_args([])) == ParserSettings()
