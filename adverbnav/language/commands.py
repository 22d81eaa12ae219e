"""Subcommands of the language front end: `parse`, `transcribe`, `listen`."""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING, Any

from adverbnav.errors import AdverbnavError, ConfigError, InstructionError
from adverbnav.language.factory import (
    PARSERS,
    InstructionParser,
    ParserSettings,
    make_parser,
    make_transcriber,
)

if TYPE_CHECKING:
    from adverbnav.language.speech import AsrSettings, WhisperTranscriber

__all__ = [
    "add_asr_options",
    "add_llm_options",
    "asr_settings",
    "checked_plan",
    "open_parser",
    "open_transcriber",
    "parser_settings",
    "register",
]


def _add_parser_options(cmd: argparse.ArgumentParser) -> None:
    cmd.add_argument(
        "--format",
        choices=("json", "text"),
        default="json",
        help="one line of JSON (default) or a readback",
    )
    cmd.add_argument("--config", help="speed tiers (TOML or YAML)")
    add_llm_options(cmd)


def add_llm_options(cmd: argparse.ArgumentParser) -> None:
    """The parser choice and the LLM's options (read by :func:`parser_settings`)."""
    cmd.add_argument(
        "--parser",
        choices=PARSERS,
        default="rules",
        help="embedded rules (default), an LLM, or auto (the rules; the LLM where they guessed)",
    )
    cmd.add_argument(
        "--strict",
        action="store_true",
        help="a plan with any warning (something assumed or ignored) is an error (exit 2)",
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


def add_asr_options(cmd: argparse.ArgumentParser) -> None:
    """Whisper's options (read by :func:`asr_settings`)."""
    cmd.add_argument(
        "--asr-model", help="CTranslate2 Whisper model folder or name (default: bundled tiny.en)"
    )
    cmd.add_argument(
        "--no-bias",
        action="store_true",
        help="do not prime Whisper with the instruction vocabulary",
    )
    cmd.add_argument("--beam-size", type=int, default=5, help="Whisper beam width (default 5)")


def parser_settings(args: argparse.Namespace) -> ParserSettings:
    """The parser settings the options of :func:`add_llm_options` and ``--config`` name."""
    from adverbnav.language.llm import LLMSettings

    llm = None
    if args.parser == "llm" or (args.parser == "auto" and (args.llm_url or args.llm_model)):
        llm = LLMSettings(
            url=args.llm_url, model=args.llm_model, prompt=args.prompt, api_key_env=args.llm_key_env
        )
    return ParserSettings(kind=args.parser, speed_config=args.config, llm=llm)


def asr_settings(args: argparse.Namespace) -> AsrSettings:
    """The Whisper settings the options of :func:`add_asr_options` name."""
    from adverbnav.language.speech import AsrSettings

    if not 1 <= args.beam_size <= 64:
        raise ConfigError(f"--beam-size must be a number from 1 to 64, not {args.beam_size}.")
    return AsrSettings(
        model=args.asr_model, vocabulary_bias=not args.no_bias, beam_size=args.beam_size
    )


def open_parser(args: argparse.Namespace) -> InstructionParser:
    """The parser the options name; an LLM falls back to the rules with a warning."""
    return make_parser(parser_settings(args), on_fallback=_warn)


def open_transcriber(args: argparse.Namespace) -> WhisperTranscriber:
    """The transcriber the options name, primed with ``--config``'s extra adverbs."""
    return make_transcriber(asr_settings(args), getattr(args, "config", None))


def register(sub: argparse._SubParsersAction) -> None:
    parse = sub.add_parser("parse", help="turn an instruction (text or audio) into a Plan (JSON)")
    parse.add_argument(
        "text", nargs="?", help="the instruction, or '-' to read one per line from stdin"
    )
    parse.add_argument(
        "--audio", metavar="FILE", help="transcribe this audio file and parse what was said"
    )
    _add_parser_options(parse)
    add_asr_options(parse)
    parse.set_defaults(func=_parse)

    transcribe = sub.add_parser("transcribe", help="print the text spoken in an audio file")
    transcribe.add_argument("file", help="WAV, FLAC, MP3 or OGG file")
    add_asr_options(transcribe)
    transcribe.set_defaults(func=_transcribe)

    listen = sub.add_parser(
        "listen", help="record an instruction from the microphone and print its Plan"
    )
    _add_parser_options(listen)
    add_asr_options(listen)
    listen.add_argument("--max-seconds", type=float, default=30.0, help="longest recording (s)")
    listen.add_argument(
        "--silence-seconds",
        type=float,
        default=1.5,
        help="pause that ends the recording (s); 0: Enter only",
    )
    listen.add_argument("--device", help="input device index or name (default: system default)")
    listen.add_argument("--no-enter", action="store_true", help="start listening at once")
    listen.add_argument(
        "--confirm", action="store_true", help="read the plan back and ask before printing it"
    )
    listen.set_defaults(func=_listen)


def _render(plan: Any, fmt: str) -> str:
    return plan.readback() if fmt == "text" else plan.to_json()


def checked_plan(plan: Any, args: argparse.Namespace) -> Any:
    """The plan, or under --strict an error when the parser had to assume or ignore something."""
    if getattr(args, "strict", False) and plan.warnings:
        raise InstructionError(
            f"--strict: the plan needed assumptions ({'; '.join(plan.warnings)}); "
            "say the instruction more plainly or leave out --strict."
        )
    return plan


def instruction_plan(args: argparse.Namespace) -> tuple[str, object]:
    """(what was said, Plan) from --instruction TEXT or --audio FILE."""
    if (args.instruction is None) == (args.audio is None):
        raise InstructionError("Give exactly one of --instruction TEXT or --audio FILE.")
    text = args.instruction
    if args.audio is not None:
        text = open_transcriber(args).transcribe(args.audio).text
        print(f'heard: "{text}"', flush=True)
    if not text or not text.strip():
        raise InstructionError("The instruction is empty; say where and how to drive.")
    parser = open_parser(args)
    try:
        plan = checked_plan(parser.parse(text), args)
    finally:
        parser.close()
    if getattr(args, "confirm", False):
        from adverbnav.language.confirm import confirm_plan

        confirm_plan(plan)
    return text, plan


def _warn(message: str) -> None:
    print(f"adverbnav: warning: {message}", file=sys.stderr, flush=True)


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
        transcript = open_transcriber(args).transcribe(samples, name=f"'{args.audio}'")
        print(f"heard: {transcript.text}", file=sys.stderr, flush=True)
        text = transcript.text
    parser = open_parser(args)
    try:
        if text is None and args.text == "-":
            failed = 0
            for line in sys.stdin:
                if not line.strip():
                    continue
                try:
                    print(_render(checked_plan(parser.parse(line), args), args.format), flush=True)
                except AdverbnavError as exc:
                    failed += 1
                    print(json.dumps({"error": str(exc)}), flush=True)
            if failed:
                print(
                    f"adverbnav: {failed} instruction line{'s' if failed > 1 else ''} failed; "
                    "see the error lines above.",
                    file=sys.stderr,
                    flush=True,
                )
            return 2 if failed else 0
        plan = parser.parse(text if text is not None else args.text)
        print(_render(checked_plan(plan, args), args.format))
        return 0
    finally:
        parser.close()


def _transcribe(args: argparse.Namespace) -> int:
    from adverbnav.language.speech import load_audio

    samples = load_audio(args.file)  # bad audio is reported before the model loads
    print(open_transcriber(args).transcribe(samples, name=f"'{args.file}'").text)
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
    transcript = open_transcriber(args).transcribe(samples, name="from the microphone")
    print(f"heard: {transcript.text}", file=sys.stderr, flush=True)
    parser = open_parser(args)
    try:
        plan = checked_plan(parser.parse(transcript.text), args)
        if args.confirm:
            from adverbnav.language.confirm import confirm_plan

            confirm_plan(plan)
        print(_render(plan, args.format))
    finally:
        parser.close()
    return 0
