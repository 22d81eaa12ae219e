"""Chat backends for the LLM parser, each one ``complete(messages, json_schema) -> str`` plus
``close()``: ``OpenAIChatBackend`` (any OpenAI-compatible ``/v1/chat/completions``: hosted APIs,
Ollama, vLLM, llama.cpp's server; key from an environment variable; timeouts and retries) and
``LlamaCppBackend`` (a local GGUF file through llama-cpp-python, ``pip install 'adverbnav[llm]'``).
"""

from __future__ import annotations

import json
import os
import re
import time
import urllib.error
import urllib.request
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from adverbnav.errors import ConfigError, DependencyNotInstalled, LLMError, ModelError
from adverbnav.language.llm_prompts import PROMPT_STYLES, Message

__all__ = ["ChatBackend", "LLMSettings", "LlamaCppBackend", "OpenAIChatBackend", "make_backend"]


class ChatBackend(Protocol):
    """A chat model: messages in, the assistant's text out."""

    name: str

    def complete(self, messages: list[Message], json_schema: dict[str, Any] | None = None) -> str:
        """The answer to ``messages``; with ``json_schema``, constrained to it where possible."""
        ...

    def close(self) -> None: ...


@dataclass(frozen=True)
class LLMSettings:
    """Which model answers and how it is called."""

    url: str | None = None
    """OpenAI-compatible endpoint, e.g. http://localhost:8080/v1; None: a local GGUF file."""
    model: str | None = None
    """Model name at the endpoint, or the path of a .gguf file when ``url`` is None."""
    prompt: str = "paper"
    """Prompt style: 'paper' or 'json'."""
    api_key_env: str = "ADVERBNAV_LLM_API_KEY"
    """Environment variable holding the endpoint's API key (OPENAI_API_KEY is tried next)."""
    timeout_s: float = 120.0
    """Seconds to wait for one HTTP answer."""
    retries: int = 2
    """Extra HTTP attempts after a timeout, a refused connection, HTTP 429 or 5xx."""
    max_tokens: int = 256
    """Longest answer (tokens)."""
    temperature: float = 0.0
    """Sampling temperature; 0 answers the same way every time."""
    seed: int = 0
    """Sampling seed, for backends that take one."""
    n_ctx: int = 2048
    """Context window of a local GGUF model (tokens)."""
    n_threads: int | None = None
    """CPU threads of a local GGUF model; None: llama.cpp's choice."""


def _chat_url(url: str) -> str:
    url = url.rstrip("/")
    if url.endswith("/chat/completions"):
        return url
    if re.search(r"/v\d+$", url):
        return url + "/chat/completions"
    return url + "/v1/chat/completions"


class OpenAIChatBackend:
    """Any OpenAI-compatible chat endpoint over HTTP (standard library only)."""

    def __init__(self, settings: LLMSettings) -> None:
        if not settings.url or not re.match(r"^https?://", settings.url):
            raise ConfigError(
                f"The LLM URL '{settings.url}' is not an http(s) URL; give e.g. "
                "--llm-url http://localhost:8080/v1."
            )
        self.settings = settings
        self.url = _chat_url(settings.url)
        self.model = settings.model or "default"
        self.name = f"{self.model} at {self.url}"
        self._key = os.environ.get(settings.api_key_env) or os.environ.get("OPENAI_API_KEY")
        self._format = 0

    def _post(self, body: dict[str, Any]) -> dict[str, Any]:
        headers = {"Content-Type": "application/json"}
        if self._key:
            headers["Authorization"] = f"Bearer {self._key}"
        data = json.dumps(body).encode("utf-8")
        last = "no attempt"
        for attempt in range(self.settings.retries + 1):
            if attempt:
                time.sleep(min(0.5 * 2 ** (attempt - 1), 4.0))
            request = urllib.request.Request(self.url, data=data, headers=headers, method="POST")
            try:
                with urllib.request.urlopen(request, timeout=self.settings.timeout_s) as response:
                    return json.loads(response.read().decode("utf-8"))
            except urllib.error.HTTPError as exc:
                detail = exc.read().decode("utf-8", "replace")[:200].strip()
                if exc.code in (401, 403):
                    raise LLMError(
                        f"The LLM endpoint {self.url} refused the key (HTTP {exc.code}); set "
                        f"{self.settings.api_key_env} to a valid API key."
                    ) from None
                if "response_format" in body and "response_format" in detail:
                    raise _HTTPRejected(exc.code, detail) from None  # some servers say 500
                if exc.code == 429 or exc.code >= 500:
                    last = f"HTTP {exc.code}: {detail}"
                    continue
                raise _HTTPRejected(exc.code, detail) from None
            except (urllib.error.URLError, TimeoutError, ConnectionError, OSError) as exc:
                last = str(getattr(exc, "reason", exc)) or type(exc).__name__
                continue
            except (json.JSONDecodeError, UnicodeDecodeError):
                raise LLMError(f"The LLM endpoint {self.url} did not answer with JSON.") from None
        raise LLMError(
            f"The LLM endpoint {self.url} cannot be reached after {self.settings.retries + 1} "
            f"attempts ({last}); check --llm-url and that the server is running."
        )

    def complete(self, messages: list[Message], json_schema: dict[str, Any] | None = None) -> str:
        body: dict[str, Any] = {
            "model": self.model,
            "messages": messages,
            "temperature": self.settings.temperature,
            "max_tokens": self.settings.max_tokens,
            "seed": self.settings.seed,
        }
        formats: list[dict[str, Any] | None] = [None]
        if json_schema is not None:
            formats = [
                # OpenAI, vLLM, Ollama, llama.cpp's llama-server
                {"type": "json_schema", "json_schema": {"name": "plan", "schema": json_schema}},
                # llama-cpp-python's server
                {"type": "json_object", "schema": json_schema},
                None,
            ][self._format :]
        for index, response_format in enumerate(formats):
            if response_format is None:
                body.pop("response_format", None)
            else:
                body["response_format"] = response_format
            try:
                reply = self._post(body)
                break
            except _HTTPRejected as exc:
                if index == len(formats) - 1:
                    raise LLMError(
                        f"The LLM endpoint {self.url} rejected the request ({exc})."
                    ) from None
                self._format += 1  # this server does not take that format; remember it
        try:
            content = reply["choices"][0]["message"]["content"]
        except (KeyError, IndexError, TypeError):
            raise LLMError(
                f"The LLM endpoint {self.url} answered without choices[0].message.content."
            ) from None
        if not isinstance(content, str):
            raise LLMError(f"The LLM endpoint {self.url} answered with no text.")
        return content

    def close(self) -> None:
        """Nothing is held between requests."""


class _HTTPRejected(Exception):
    def __init__(self, code: int, detail: str) -> None:
        super().__init__(f"HTTP {code}: {detail}")
        self.code = code


class LlamaCppBackend:
    """A local GGUF model through llama-cpp-python, loaded once; JSON mode is grammar-constrained."""

    def __init__(self, settings: LLMSettings) -> None:
        path = Path(settings.model or "")
        if not path.is_file():
            raise ModelError(
                f"The GGUF model '{path}' does not exist; give the path of a .gguf file."
            )
        try:
            from llama_cpp import Llama
        except ImportError:
            raise DependencyNotInstalled("llama-cpp-python", "llm") from None
        self.settings = settings
        self.name = path.name
        try:
            self._llm = Llama(
                model_path=str(path),
                n_ctx=settings.n_ctx,
                n_threads=settings.n_threads or os.cpu_count(),
                seed=settings.seed,
                verbose=False,
            )
        except (ValueError, RuntimeError, OSError) as exc:
            raise ModelError(
                f"The GGUF model '{path}' cannot be loaded ({exc}); check the file."
            ) from None

    def complete(self, messages: list[Message], json_schema: dict[str, Any] | None = None) -> str:
        if self._llm is None:
            raise LLMError("The local LLM was closed; create a new backend.")
        extra: dict[str, Any] = {}
        if json_schema is not None:
            extra["response_format"] = {"type": "json_object", "schema": json_schema}
        try:
            reply = self._llm.create_chat_completion(
                messages=messages,
                temperature=self.settings.temperature,
                max_tokens=self.settings.max_tokens,
                seed=self.settings.seed,
                **extra,
            )
            return reply["choices"][0]["message"]["content"] or ""
        except (ValueError, RuntimeError, KeyError, IndexError) as exc:
            raise LLMError(f"The local LLM failed ({exc}).") from None

    def close(self) -> None:
        llm, self._llm = getattr(self, "_llm", None), None
        if llm is not None:
            llm.close()


def make_backend(settings: LLMSettings) -> ChatBackend:
    """The backend ``settings`` names: an HTTP endpoint if ``url`` is set, else a GGUF file."""
    if settings.prompt not in PROMPT_STYLES:
        raise ConfigError(f"Unknown prompt style '{settings.prompt}'; use paper or json.")
    if settings.url:
        return OpenAIChatBackend(settings)
    if settings.model and settings.model.lower().endswith(".gguf"):
        return LlamaCppBackend(settings)
    raise ConfigError(
        "The LLM parser needs a model: give --llm-url URL --llm-model NAME for an "
        "OpenAI-compatible server, or --llm-model FILE.gguf for a local model."
    )
