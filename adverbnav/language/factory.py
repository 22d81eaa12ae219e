"""The language front end built from settings: ``make_parser`` and ``make_transcriber``.

    parser = make_parser(ParserSettings(kind="llm", llm=LLMSettings(url=...)))
    plan = parser.parse("go slowly on the dirt road")
    parser.close()

    text = make_transcriber(AsrSettings()).transcribe("instruction.wav").text

The command line only maps its options to these settings (``language/commands.py``); a
program that is not the CLI builds the same parsers and transcribers from the same settings.
Heavy parts (the LLM, Whisper) are imported and loaded here, when asked for.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Literal, Protocol

from adverbnav.errors import ConfigError

if TYPE_CHECKING:
    from adverbnav.language.llm import LLMSettings
    from adverbnav.language.speech import AsrSettings, WhisperTranscriber
    from adverbnav.plan import Plan

__all__ = ["PARSERS", "InstructionParser", "ParserSettings", "make_parser", "make_transcriber"]

PARSERS = ("rules", "llm")


class InstructionParser(Protocol):
    """Text -> Plan; ``close()`` releases a loaded model."""

    def parse(self, text: str) -> Plan: ...

    def close(self) -> None: ...


@dataclass(frozen=True)
class ParserSettings:
    """Which parser turns an instruction into a Plan."""

    kind: Literal["rules", "llm"] = "rules"
    """``rules`` (embedded, offline) or ``llm``."""
    speed_config: str | None = None
    """Speed tiers file (TOML or YAML); None: the shipped tiers."""
    llm: LLMSettings | None = None
    """The LLM and how it is called (``kind="llm"``); None: ``LLMSettings()``."""


class _RulesParser:
    """The rules parser with the ``close`` every parser has."""

    def __init__(self, rules) -> None:
        self._rules = rules

    def parse(self, text: str) -> Plan:
        return self._rules.parse(text)

    def close(self) -> None:
        """Nothing to release."""


def make_parser(
    settings: ParserSettings | None = None, on_fallback: Callable[[str], None] | None = None
) -> InstructionParser:
    """The parser ``settings`` name; an LLM is loaded once, here. ``on_fallback(message)`` is
    told when the LLM's answer is unusable and the rules parser answers instead."""
    from adverbnav.language.adverbs import load_speed_config

    settings = settings or ParserSettings()
    if settings.kind not in PARSERS:
        raise ConfigError(f"Unknown parser '{settings.kind}'; use one of: {', '.join(PARSERS)}.")
    config = load_speed_config(settings.speed_config)
    if settings.kind == "llm":
        from adverbnav.language.llm import LLMSettings, make_llm_parser

        return make_llm_parser(settings.llm or LLMSettings(), config, on_fallback=on_fallback)
    from adverbnav.language.rules import RulesParser

    return _RulesParser(RulesParser(config))


def make_transcriber(
    settings: AsrSettings | None = None, speed_config: str | None = None
) -> WhisperTranscriber:
    """The process-wide Whisper transcriber for ``settings``, primed with the extra adverbs
    of ``speed_config`` (a speed tiers file) when given."""
    from adverbnav.language.speech import AsrSettings, shared_transcriber

    settings = settings or AsrSettings()
    if settings.beam_size < 1:
        raise ConfigError(f"--beam-size must be 1 or more, not {settings.beam_size}.")
    if speed_config:
        from adverbnav.language.adverbs import load_speed_config

        words = tuple(load_speed_config(speed_config).words)
        settings = replace(settings, bias_words=(*settings.bias_words, *words))
    return shared_transcriber(settings)
