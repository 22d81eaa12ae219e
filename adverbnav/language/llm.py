"""Text -> Plan with a large language model, as the reference system does (GPT-3.5 there).

    instruction --prompt--> chat backend --answer--> answer parser --> Plan
                                  |                       | (fails twice, or backend down)
                                  +-----------------------+--> RulesParser, with a warning

Prompts and answer parsing live in ``llm_prompts.py``, the backends in ``llm_backends.py``
(both re-exported here).

An answer that does not parse is sent back once with the error; if the second answer fails
too, or the backend cannot be reached, the rules parser answers and the result says why.
"""

from __future__ import annotations

import re
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from adverbnav.errors import AdverbnavError, ConfigError
from adverbnav.language.adverbs import SpeedConfig, SpeedLexicon
from adverbnav.language.llm_backends import (
    ChatBackend,
    LlamaCppBackend,
    LLMSettings,
    OpenAIChatBackend,
    make_backend,
)
from adverbnav.language.llm_prompts import (
    PROMPT_STYLES,
    RETRY_PROMPT,
    answer_schema,
    messages_for,
    parse_json_answer,
    parse_paper_answer,
)
from adverbnav.language.safety import check_plan, check_speeds_said
from adverbnav.plan import Plan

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
    "PlanSource",
    "make_backend",
    "make_llm_parser",
    "messages_for",
    "parse_json_answer",
    "parse_paper_answer",
]


class PlanSource(StrEnum):
    """Which parser gave a plan: the LLM's answer, or the rules parser behind it."""

    LLM = "llm"
    RULES = "rules"


class LLMFallbackWarning(UserWarning):
    """The LLM gave no usable plan, so the rules parser takes over; the message says why."""


@dataclass(frozen=True)
class LLMResult:
    """What the LLM parser did for one instruction."""

    plan: Plan
    """The plan used."""
    source: PlanSource
    """``LLM`` when the model's answer gave the plan, ``RULES`` when the rules parser did."""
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
            return LLMResult(
                plan=self.fallback.parse(text), source=PlanSource.RULES, reason="empty text"
            )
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
                    {"role": "user", "content": RETRY_PROMPT.format(error=str(exc))},
                ]
                continue
            return LLMResult(
                plan=plan,
                source=PlanSource.LLM,
                answers=tuple(answers),
                seconds=time.perf_counter() - start,
            )
        seconds = time.perf_counter() - start
        self.on_fallback(f"the LLM gave no usable plan ({reason}); the rules parser takes over.")
        plan = self.fallback.parse(text)
        return LLMResult(
            plan=plan,
            source=PlanSource.RULES,
            answers=tuple(answers),
            reason=reason,
            seconds=seconds,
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
