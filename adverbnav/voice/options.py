"""The listener's command-line side, shared by ``run``/``demo`` and ``drive``: ``--say`` and
``--listen`` to a :class:`VoiceConfig`, and the lines a run's voice summary prints."""

from __future__ import annotations

import argparse
from dataclasses import replace

from adverbnav.errors import ConfigError

__all__ = ["voice_config", "voice_lines"]


def voice_config(args: argparse.Namespace):
    """The listener's settings from ``--say`` / ``--listen`` (None: no listener); a bad
    ``--say`` or both options at once is one sentence, before anything starts. ``--asr-model``
    is the Whisper model of the listener's plan channel too."""
    say, listen = getattr(args, "say", []), getattr(args, "listen", False)
    if not say and not listen:
        return None
    if say and listen:
        raise ConfigError("Give either --say clips or --listen, not both.")
    from adverbnav.voice.drive import VoiceConfig
    from adverbnav.voice.feed import parse_say
    from adverbnav.voice.listener import ListenerSettings

    settings = ListenerSettings()
    model = getattr(args, "asr_model", None)
    if model is not None:
        settings = replace(settings, asr=replace(settings.asr, model=model))
    return VoiceConfig(say=tuple(parse_say(spec) for spec in say), listen=listen, settings=settings)


def voice_lines(voice: dict | None) -> list[str]:
    """One line per voice stop and per amendment heard, from a summary's ``voice`` block."""
    if not voice:
        return []
    lines = []
    for stop in voice["stops"]:
        late = "" if stop["latency_s"] is None else f", {stop['latency_s']:.2f} s after the word"
        lines.append(f"  voice stop ('{stop['word']}') at {stop['command_t']:.1f} s{late}")
    for heard in voice["amendments"]:
        lines.append(f'  heard at {heard["t"]:.1f} s: "{heard["text"]}" -> {heard["readback"]}')
    return lines
