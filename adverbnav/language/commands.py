"""Subcommands of the language front end: `parse`, `transcribe`, `listen`."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from adverbnav.errors import AdverbnavError, ConfigError, InstructionError

__all__ = ["register"]


def _add_parser_options(cmd: argparse.ArgumentParser) -> None:
    cmd.add_argument(
        "--format",
        choices=("json", "text"),
        default="json",
        help="one line of JSON (default) or a readback",
    )
    cmd.add_argument("--config", help="speed tiers (TOML or YAML)")
    cmd.add_argument(
        "--parser",
        choices=("rules", "llm"),
        default="rules",
        help="embedded rules (default) or an LLM",
    )
    cmd.add_argument("--llm-url", help="OpenAI-compatible endpoint, e.g. http://localhost:8080/v1")
    cmd.add_argument("--llm-model", help="model name at --llm-url, or a local FILE.gguf")
    cmd.add_argument(
        "--prompt",
        choices=("paper", "json"),
        default="paper",
        help="LLM prompt style (default: paper)",
    )
    cmd.add_argument(
        "--llm-key-env",
        default="ADVERBNAV_LLM_API_KEY",
        help="environment variable with the endpoint's API key (OPENAI_API_KEY is tried next)",
    )


def _add_asr_options(cmd: argparse.ArgumentParser) -> None:
    cmd.add_argument(
        "--asr-model", help="CTranslate2 Whisper model folder or name (default: bundled tiny.en)"
    )
    cmd.add_argument(
        "--no-bias",
        action="store_true",
        help="do not prime Whisper with the instruction vocabulary",
    )
    cmd.add_argument("--beam-size", type=int, default=5, help="Whisper beam width (default 5)")


def register(sub: argparse._SubParsersAction) -> None:
    parse = sub.add_parser("parse", help="turn an instruction (text or audio) into a Plan (JSON)")
    parse.add_argument(
        "text", nargs="?", help="the instruction, or '-' to read one per line from stdin"
    )
    parse.add_argument(
        "--audio", metavar="FILE", help="transcribe this audio file and parse what was said"
    )
    _add_parser_options(parse)
    _add_asr_options(parse)
    parse.set_defaults(func=_parse)

    transcribe = sub.add_parser("transcribe", help="print the text spoken in an audio file")
    transcribe.add_argument("file", help="WAV, FLAC, MP3 or OGG file")
    _add_asr_options(transcribe)
    transcribe.set_defaults(func=_transcribe)

    listen = sub.add_parser(
        "listen", help="record an instruction from the microphone and print its Plan"
    )
    _add_parser_options(listen)
    _add_asr_options(listen)
    listen.add_argument("--max-seconds", type=float, default=30.0, help="longest recording (s)")
    listen.add_argument(
        "--silence-seconds",
        type=float,
        default=1.5,
        help="pause that ends the recording (s); 0: Enter only",
    )
    listen.add_argument("--device", help="input device index or name (default: system default)")
    listen.add_argument("--no-enter", action="store_true", help="start listening at once")
    listen.set_defaults(func=_listen)


def _render(plan: Any, fmt: str) -> str:
    return plan.readback() if fmt == "text" else plan.to_json()


def _warn(message: str) -> None:
    print(f"adverbnav: warning: {message}", file=sys.stderr, flush=True)


class _Parser:
    """The text parser a command asked for; the LLM is loaded once for all instructions."""

    def __init__(self, args: argparse.Namespace) -> None:
        from adverbnav.language.adverbs import load_speed_config

        config = load_speed_config(args.config)
        self._llm = None
        if args.parser == "llm":
            from adverbnav.language.llm import LLMSettings, make_llm_parser

            settings = LLMSettings(
                url=args.llm_url,
                model=args.llm_model,
                prompt=args.prompt,
                api_key_env=args.llm_key_env,
            )
            self._llm = make_llm_parser(settings, config, on_fallback=_warn)
        else:
            from adverbnav.language.rules import RulesParser

            self._rules = RulesParser(config)

    def parse(self, text: str) -> Any:
        if self._llm is None:
            return self._rules.parse(text)
        return self._llm.parse(text)

    def close(self) -> None:
        if self._llm is not None:
            self._llm.close()


def _transcriber(args: argparse.Namespace) -> Any:
    """The process-wide Whisper model, primed with the config's extra adverbs if any."""
    from adverbnav.language.speech import AsrSettings, shared_transcriber

    words: tuple[str, ...] = ()
    if getattr(args, "config", None):
        from adverbnav.language.adverbs import load_speed_config

        words = tuple(load_speed_config(args.config).words)
    if not 1 <= args.beam_size <= 64:
        raise ConfigError(f"--beam-size must be a number from 1 to 64, not {args.beam_size}.")
    settings = AsrSettings(
        model=args.asr_model,
        vocabulary_bias=not args.no_bias,
        bias_words=words,
        beam_size=args.beam_size,
    )
    return shared_transcriber(settings)


def _empty() -> InstructionError:
    return InstructionError(
        "The instruction is empty; say where and how to drive, e.g. 'go slowly on the dirt road'."
    )


def _parse(args: argparse.Namespace) -> int:
    if args.audio is not None and args.text is not None:
        raise InstructionError("Give either an instruction text or --audio FILE, not both.")
    if args.audio is None and (args.text is None or not args.text.strip()):
        raise _empty()
    text = None
    if args.audio is not None:
        from adverbnav.language.speech import load_audio

        samples = load_audio(args.audio)  # bad audio is reported before the model loads
        transcript = _transcriber(args).transcribe(samples, name=f"'{args.audio}'")
        print(f"heard: {transcript.text}", file=sys.stderr, flush=True)
        text = transcript.text
    parser = _Parser(args)
    try:
        if text is None and args.text == "-":
            for line in sys.stdin:
                if not line.strip():
                    continue
                try:
                    print(_render(parser.parse(line), args.format), flush=True)
                except AdverbnavError as exc:
                    print(json.dumps({"error": str(exc)}), flush=True)
            return 0
        print(_render(parser.parse(text if text is not None else args.text), args.format))
        return 0
    finally:
        parser.close()


def _transcribe(args: argparse.Namespace) -> int:
    from adverbnav.language.speech import load_audio

    samples = load_audio(args.file)  # bad audio is reported before the model loads
    print(_transcriber(args).transcribe(samples, name=f"'{args.file}'").text)
    return 0


def _listen(args: argparse.Namespace) -> int:
    from adverbnav.language.speech import RecordSettings, record

    device: int | str | None = args.device
    if isinstance(device, str) and device.isdigit():
        device = int(device)
    if not (0 < args.max_seconds <= 600 and 0 <= args.silence_seconds <= 600):
        raise ConfigError(
            "--max-seconds must be in (0, 600] and --silence-seconds in [0, 600]; "
            f"got {args.max_seconds} and {args.silence_seconds}."
        )
    settings = RecordSettings(max_s=args.max_seconds, silence_s=args.silence_seconds, device=device)
    samples = record(settings, wait_for_enter=not args.no_enter)
    transcript = _transcriber(args).transcribe(samples, name="from the microphone")
    print(f"heard: {transcript.text}", file=sys.stderr, flush=True)
    parser = _Parser(args)
    try:
        print(_render(parser.parse(transcript.text), args.format))
    finally:
        parser.close()
    return 0
