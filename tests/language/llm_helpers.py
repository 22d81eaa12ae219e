"""What the LLM tests share: the gold plans, recorded real answers, a replaying chat backend
and a local OpenAI-style HTTP endpoint."""

from __future__ import annotations

import json
import socket
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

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


class ChatServer:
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


def chat_reply(content: str) -> dict:
    """An OpenAI chat-completions reply whose answer is ``content``."""
    return {"choices": [{"message": {"role": "assistant", "content": content}}]}


def free_port() -> int:
    """A loopback TCP port that nothing listens on now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]
