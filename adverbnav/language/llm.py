"""Text -> Plan with a large language model, as the reference system does (GPT-3.5 there).

    instruction --prompt--> chat backend --answer--> answer parser --> Plan
                                  |                       | (fails twice, or backend down)
                                  +-----------------------+--> RulesParser, with a warning

Two prompt styles:

``paper``  a few-shot prompt in the reference's style: the answer lists, in driving order, one
           line per leg starting with ``*`` (``* terrain: adverb``) and one line per landmark
           starting with ``#``; the i-th landmark ends the i-th leg. We add ``!`` lines for
           terrains to avoid. Adverbs become m/s through the same SpeedLexicon as the rules
           parser, so a robot's speed config applies to both.
``json``   the Plan's JSON Schema in the prompt; backends that can constrain decoding by a
           schema (llama.cpp, its server, OpenAI, vLLM) are asked to.

Backends, each one ``complete(messages, json_schema) -> str`` plus ``close()``:
``OpenAIChatBackend`` (any OpenAI-compatible ``/v1/chat/completions``: hosted APIs, Ollama,
vLLM, llama.cpp's server; key from an environment variable; timeouts and retries) and
``LlamaCppBackend`` (a local GGUF file through llama-cpp-python, ``pip install 'adverbnav[llm]'``).

An answer that does not parse is sent back once with the error; if the second answer fails
too, or the backend cannot be reached, the rules parser answers and the result says why.
"""

from __future__ import annotations

import copy
import json
import os
import re
import time
import urllib.error
import urllib.request
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from adverbnav.errors import (
    AdverbnavError,
    ConfigError,
    DependencyNotInstalled,
    LLMError,
    ModelError,
    PlanError,
)
from adverbnav.language.adverbs import SpeedConfig, SpeedLexicon
from adverbnav.language.safety import check_plan, check_speeds_said
from adverbnav.plan import Plan, normalize_phrase

__all__ = [
    "PROMPT_STYLES",
    "answer_schema",
    "ChatBackend",
    "LLMFallbackWarning",
    "LLMParser",
    "LLMResult",
    "LLMSettings",
    "LlamaCppBackend",
    "OpenAIChatBackend",
    "make_backend",
    "make_llm_parser",
    "messages_for",
    "parse_json_answer",
    "parse_paper_answer",
]

PROMPT_STYLES = ("paper", "json")
Message = dict[str, str]


class LLMFallbackWarning(UserWarning):
    """The LLM gave no usable plan, so the rules parser takes over; the message says why."""


# ---------------------------------------------------------------------------------------------
# Prompts

_PAPER_SYSTEM = """\
You turn a spoken driving instruction for an off-road robot into a short list.
The drive is split into legs; a landmark that the robot sees or passes ends a leg.
Answer with lines only, in driving order:
* <terrain to drive on>: <adverb or speed phrase said for that leg>
# <landmark that ends that leg>
! <terrain to stay off>
Rules:
- one * line per leg; write the terrain and adverb words as the speaker said them, without "the";
- a change of speed or terrain after a landmark starts a new * line, even on the same terrain;
- alternatives go on the same * line, most preferred first, separated by " or ";
- if a leg does not say its terrain, repeat the terrain of the leg before;
- if a leg does not say its speed, write "none" after the colon;
- one # line per landmark, in the order they are met: the first # ends the first leg;
- a landmark where the robot must stop is the last # line, with no * line after it;
- a place only driven past, with no change and no stop, is not a landmark;
- no other text."""

_PAPER_SHOTS = (
    (
        "Head along the paved track quickly. Once you pass the green container, slow down. "
        "At the wooden post, take the pebble path.",
        "* paved track: quickly\n* paved track: slow down\n* pebble path: none\n"
        "# green container\n# wooden post",
    ),
    (
        "Cruise along the forest lane until the stone wall, then speed up until the old shed.",
        "* forest lane: none\n* forest lane: speed up\n# stone wall\n# old shed",
    ),
    (
        "Ride gently on the clay road, stay off the wet sand, and stop at the metal hut.",
        "* clay road: gently\n! wet sand\n# metal hut",
    ),
    (
        "Use the cement lane, or the short grass if the lane is blocked, at 4 km/h until you "
        "see the white van, then go very fast.",
        "* cement lane or short grass: 4 km/h\n* cement lane or short grass: very fast\n# white van",
    ),
)

_JSON_SYSTEM = """\
You turn a spoken driving instruction for an off-road robot into a plan in JSON.
A plan is a list of legs in driving order. For each leg give:
terrain (preferred terrains, most preferred first, words as said, without "the"),
avoid (terrains to stay off), speed (m/s), adverb (the speed words as said, or null when the
speed is a number or carried over), until (the landmark that ends the leg, or null), turn
("left" or "right" when the speaker says which branch to take at the leg's next fork, else null).
A landmark where the robot must stop is the until of the last leg. Unsaid terrain, avoid and
speed carry over from the leg before. Speeds: very slowly 0.75, slowly 1.5, moderately 2.0,
quickly or briskly 3.0, very fast 4.0, nothing said 3.0; numbers with units as said.
Answer with the JSON object only, matching this JSON Schema:
"""

_JSON_SHOT = (
    "Head along the paved track quickly. Once you pass the green container, slow down and "
    "avoid the wet sand.",
    json.dumps(
        {
            "legs": [
                {
                    "terrain": ["paved track"],
                    "avoid": [],
                    "speed": 3.0,
                    "adverb": "quickly",
                    "until": "green container",
                    "turn": None,
                },
                {
                    "terrain": ["paved track"],
                    "avoid": ["wet sand"],
                    "speed": 1.5,
                    "adverb": "slow down",
                    "until": None,
                    "turn": None,
                },
            ]
        }
    ),
)

_RETRY = (
    "That answer cannot be used: {error} Answer the same instruction again, in exactly the "
    "format asked for, with nothing else."
)


def answer_schema() -> dict[str, Any]:
    """The Plan's JSON Schema with every leg field required.

    Constrained decoding may skip optional fields, and a model that leaves out ``terrain``
    loses the leg's terrain; requiring each field makes it write them all.
    """
    schema = copy.deepcopy(Plan.json_schema())
    schema.get("properties", {}).pop("warnings", None)  # the parser's notes, not the model's
    for definition in schema.get("$defs", {}).values():
        if definition.get("type") == "object":
            definition["required"] = list(definition.get("properties", {}))
    return schema


def messages_for(text: str, prompt: str = "paper") -> list[Message]:
    """The chat messages that ask for the plan of ``text`` in prompt style ``prompt``."""
    if prompt == "paper":
        messages = [{"role": "system", "content": _PAPER_SYSTEM}]
        for shot, answer in _PAPER_SHOTS:
            messages += [
                {"role": "user", "content": shot},
                {"role": "assistant", "content": answer},
            ]
    elif prompt == "json":
        schema = json.dumps(answer_schema(), separators=(",", ":"))
        messages = [
            {"role": "system", "content": _JSON_SYSTEM + schema},
            {"role": "user", "content": _JSON_SHOT[0]},
            {"role": "assistant", "content": _JSON_SHOT[1]},
        ]
    else:
        raise ConfigError(
            f"Unknown prompt style '{prompt}'; use one of {', '.join(PROMPT_STYLES)}."
        )
    messages.append({"role": "user", "content": " ".join(text.split())})
    return messages


# ---------------------------------------------------------------------------------------------
# Answer parsers

_NONE_WORDS = {"", "none", "null", "n/a", "na", "-", "same", "no adverb", "not said", "unknown"}
_NOT_LANDMARKS = {"stop", "stop there", "stop here", "end", "finish", "destination"}
_LINE = re.compile(r"^\s*(?:[-•]\s*)?([*#!])\s*(.*?)\s*$")
_SPLIT_ALTERNATIVES = re.compile(r"\s*(?:\bor\b|,|;|/|\|)\s*")


def _clean(phrase: str) -> str:
    phrase = phrase.strip().strip("\"'`.").strip()
    phrase = re.sub(r"^(?:terrain|landmark|avoid)\s*[:=]\s*", "", phrase, flags=re.I)
    return normalize_phrase(phrase)


def parse_paper_answer(answer: str, lexicon: SpeedLexicon | None = None) -> Plan:
    """Read a ``*`` / ``#`` / ``!`` answer (see the module docstring) into a Plan.

    Legs come from the ``*`` lines in order; the i-th ``#`` line ends the i-th leg (extra
    landmarks add legs that carry everything over); ``!`` lines add terrains to avoid to the
    leg they follow, and avoid carries over like every unsaid attribute. Raises LLMError when
    the answer holds no ``*``, ``#`` or ``!`` line. A terrain both preferred and avoided in
    a leg stays preferred; '# stop' is not a landmark (the last '#' already says where to stop).
    """
    lexicon = lexicon or SpeedLexicon()
    legs: list[dict[str, Any]] = []
    landmarks: list[str] = []
    pending_avoid: list[str] = []
    for raw in answer.replace("**", "").splitlines():
        match = _LINE.match(raw)
        if not match:
            continue
        mark, body = match.groups()
        if mark == "#":
            landmark = _clean(body)
            if landmark and landmark not in _NONE_WORDS | _NOT_LANDMARKS:
                landmarks.append(landmark)
        elif mark == "!":
            avoid = [_clean(p) for p in _SPLIT_ALTERNATIVES.split(body)]
            target = legs[-1]["avoid"] if legs else pending_avoid
            target.extend(a for a in avoid if a and a not in _NONE_WORDS and a not in target)
        else:
            terrain_text, _, adverb_text = body.rpartition(":") if ":" in body else (body, "", "")
            terrains = [_clean(p) for p in _SPLIT_ALTERNATIVES.split(terrain_text)]
            terrains = [t for t in terrains if t and t not in _NONE_WORDS]
            legs.append({"terrain": terrains, "avoid": [], "adverb_text": adverb_text.strip()})
            if pending_avoid:
                legs[-1]["avoid"].extend(pending_avoid)
                pending_avoid = []
    if not legs and not landmarks and not pending_avoid:
        raise LLMError(
            "The answer has no line starting with '*' (terrain: adverb) or '#' (landmark)."
        )
    if not legs:
        legs.append({"terrain": [], "avoid": list(pending_avoid), "adverb_text": ""})
    while len(landmarks) > len(legs):
        legs.append({"terrain": [], "avoid": [], "adverb_text": ""})
    plan_legs = []
    speed: float | None = None
    terrain: list[str] = []
    avoid: list[str] = []
    for index, leg in enumerate(legs):
        terrain = leg["terrain"] or terrain
        avoid = [a for a in leg["avoid"] or avoid if a not in terrain]
        adverb_text = " ".join(leg["adverb_text"].lower().strip(" .\"'").split())
        mention = None if adverb_text in _NONE_WORDS else lexicon.find(adverb_text, speed)
        adverb = None
        if mention is not None:
            speed, adverb = mention.speed, mention.adverb
        elif speed is None:
            speed = lexicon.config.cruise
        plan_legs.append(
            {
                "terrain": terrain,
                "avoid": avoid,
                "speed": speed,
                "adverb": adverb,
                "until": landmarks[index] if index < len(landmarks) else None,
            }
        )
    try:
        return Plan.from_dict({"legs": plan_legs})
    except PlanError as exc:
        raise LLMError(str(exc)) from None


def _json_object(answer: str) -> Any:
    text = answer.strip()
    fenced = re.search(r"```(?:json)?\s*(.*?)```", text, flags=re.S)
    if fenced:
        text = fenced.group(1).strip()
    start = min((i for i in (text.find("{"), text.find("[")) if i >= 0), default=-1)
    if start < 0:
        raise LLMError("The answer holds no JSON object.")
    try:
        value, _ = json.JSONDecoder().raw_decode(text[start:])
    except json.JSONDecodeError as exc:
        raise LLMError(
            f"The answer is not valid JSON ({exc.msg} at character {exc.pos})."
        ) from None
    return value


def parse_json_answer(answer: str, lexicon: SpeedLexicon | None = None) -> Plan:
    """Read a JSON answer into a Plan; a speed phrase the lexicon knows sets the leg's speed.

    Taking the speed from the lexicon, not from the model's number, keeps one robot's speed
    tiers in charge. Raises LLMError naming what is wrong.
    """
    lexicon = lexicon or SpeedLexicon()
    value = _json_object(answer)
    if isinstance(value, list):
        value = {"legs": value}
    if isinstance(value, dict) and "legs" not in value and isinstance(value.get("plan"), dict):
        value = value["plan"]
    if not isinstance(value, dict) or not isinstance(value.get("legs"), list):
        raise LLMError("The JSON answer has no 'legs' list.")
    speed: float | None = None
    legs = []
    for leg in value["legs"]:
        if not isinstance(leg, dict):
            raise LLMError("Each leg of the JSON answer must be an object.")
        leg = dict(leg)
        adverb = leg.get("adverb")
        mention = (
            lexicon.find(" ".join(adverb.lower().split()), speed)
            if isinstance(adverb, str)
            else None
        )
        if mention is not None:
            leg["speed"], leg["adverb"] = mention.speed, mention.adverb
        elif leg.get("speed") is None:
            leg["speed"] = speed if speed is not None else lexicon.config.cruise
        speed = leg["speed"] if isinstance(leg["speed"], int | float) else speed
        legs.append(leg)
    try:
        return Plan.from_dict({"legs": legs})
    except PlanError as exc:
        raise LLMError(str(exc)) from None


# ---------------------------------------------------------------------------------------------
# Backends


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


# ---------------------------------------------------------------------------------------------
# The parser


@dataclass(frozen=True)
class LLMResult:
    """What the LLM parser did for one instruction."""

    plan: Plan
    """The plan used."""
    source: str
    """'llm' when the model's answer gave the plan, 'rules' when the rules parser did."""
    answers: tuple[str, ...] = field(default_factory=tuple)
    """The model's raw answers, first try first."""
    reason: str | None = None
    """Why the rules parser took over; None when the LLM answered."""
    seconds: float = 0.0
    """Wall-clock time spent on the LLM (s)."""


def _warn_fallback(message: str) -> None:
    warnings.warn(message[0].upper() + message[1:], LLMFallbackWarning, stacklevel=4)


class LLMParser:
    """Instruction -> Plan through a chat model, with one retry and the rules parser behind it."""

    def __init__(
        self,
        backend: ChatBackend,
        prompt: str = "paper",
        speed_config: SpeedConfig | None = None,
        fallback: Any | None = None,
        on_fallback: Callable[[str], None] | None = None,
    ) -> None:
        """``on_fallback(message)`` is told why, before the rules parser runs (default: an
        LLMFallbackWarning)."""
        if prompt not in PROMPT_STYLES:
            raise ConfigError(f"Unknown prompt style '{prompt}'; use paper or json.")
        self.backend = backend
        self.prompt = prompt
        self.lexicon = SpeedLexicon(speed_config)
        if fallback is None:
            from adverbnav.language.rules import RulesParser

            fallback = RulesParser(speed_config)
        self.fallback = fallback
        self.on_fallback = on_fallback or _warn_fallback

    def _read(self, answer: str, text: str) -> Plan:
        """The answer's plan through the safety rules (an unsafe one raises, so it is retried)."""
        if self.prompt == "paper":
            plan = parse_paper_answer(answer, self.lexicon)
        else:
            plan = parse_json_answer(answer, self.lexicon)
        plan = self._as_said(plan, text)
        return check_plan(
            plan, text, self.lexicon.config, avoided=self._avoided(text), lexicon=self.lexicon
        )

    def _avoided(self, text: str) -> set[str]:
        """The terrains the rules parser reads as avoided in ``text`` (none if it cannot read it)."""
        try:
            plan = self.fallback.parse(text)
        except AdverbnavError:
            return set()
        return {a for leg in plan.legs for a in leg.avoid}

    def _as_said(self, plan: Plan, text: str) -> Plan:
        """Put back the speaker's words where the model shortened an adverb phrase.

        A model often writes 'moderate speed' for 'at a moderate speed'; the plan keeps
        phrases as said, so a leg's adverb becomes the phrase of the instruction that holds
        it and means the same speed.
        """
        said = [m for m in self.lexicon.find_all(" ".join(text.lower().split())) if m.adverb]
        legs = []
        for leg in plan.legs:
            adverb = leg.adverb
            if adverb is not None:
                for mention in said:
                    longer = mention.adverb != adverb and abs(mention.speed - leg.speed) < 1e-6
                    if longer and re.search(rf"(?<!\w){re.escape(adverb)}(?!\w)", mention.adverb):
                        adverb = mention.adverb
                        break
            legs.append(leg if adverb == leg.adverb else leg.model_copy(update={"adverb": adverb}))
        return Plan(legs=legs)

    def parse_detailed(self, text: str) -> LLMResult:
        """Ask the model (twice at most); fall back to the rules parser, saying why."""
        if not text or not text.strip():
            return LLMResult(plan=self.fallback.parse(text), source="rules", reason="empty text")
        check_speeds_said(
            text, self.lexicon.config
        )  # a bad number is the speaker's, not the model's
        messages = messages_for(text, self.prompt)
        schema = answer_schema() if self.prompt == "json" else None
        answers: list[str] = []
        start = time.perf_counter()
        reason = "no answer"
        for _ in range(2):
            try:
                answer = self.backend.complete(messages, schema)
            except AdverbnavError as exc:
                reason = str(exc)
                break
            except Exception as exc:  # a third-party backend must never crash the program
                reason = f"the LLM backend failed ({type(exc).__name__}: {exc})"
                break
            answers.append(answer)
            try:
                plan = self._read(answer, text)
            except Exception as exc:  # any answer, however odd, only leads to the retry
                reason = f"its answer could not be used ({exc})"
                messages = [
                    *messages,
                    {"role": "assistant", "content": answer},
                    {"role": "user", "content": _RETRY.format(error=str(exc))},
                ]
                continue
            return LLMResult(
                plan=plan,
                source="llm",
                answers=tuple(answers),
                seconds=time.perf_counter() - start,
            )
        seconds = time.perf_counter() - start
        self.on_fallback(f"the LLM gave no usable plan ({reason}); the rules parser takes over.")
        plan = self.fallback.parse(text)
        return LLMResult(
            plan=plan, source="rules", answers=tuple(answers), reason=reason, seconds=seconds
        )

    def parse(self, text: str) -> Plan:
        """The plan of ``text`` (a fallback is reported through ``on_fallback``)."""
        return self.parse_detailed(text).plan

    def close(self) -> None:
        self.backend.close()


def make_llm_parser(
    settings: LLMSettings,
    speed_config: SpeedConfig | None = None,
    on_fallback: Callable[[str], None] | None = None,
) -> LLMParser:
    """Backend and parser for ``settings`` (the model is loaded once, here)."""
    return LLMParser(make_backend(settings), settings.prompt, speed_config, on_fallback=on_fallback)
