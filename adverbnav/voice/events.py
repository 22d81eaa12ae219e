"""What the listener hears and does, as values: keyword hits, utterances, log events."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from adverbnav.voice.amend import Amendment

__all__ = ["KeywordHit", "Utterance", "VoiceAction", "VoiceEvent", "event_dict"]


@dataclass(frozen=True)
class KeywordHit:
    """A safety word spotted: the stream time of the chunk it ended in, and processing (s)."""

    word: str
    t: float
    processing_s: float


class VoiceAction(StrEnum):
    """What an utterance or a keyword hit did to the drive."""

    AMEND = "amend"
    STOP = "stop"
    RESUME = "resume"
    RELEASE = "release"
    """A stop spotted in a change of plan (or in long talk): the brake released."""
    ASK = "ask"
    """A bolder change asked back; it applies on a spoken yes."""
    NONE = "none"


@dataclass(frozen=True)
class Utterance:
    """One speech run understood by the Whisper channel and what it did to the plan."""

    start: float
    end: float
    text: str
    amendment: Amendment | None
    action: VoiceAction
    processing_s: float
    keyword: str | None
    first_reading: str | None = None
    """Whisper's first text when ``text`` came from decoding the run again (``redecode``)."""


@dataclass(frozen=True)
class VoiceEvent:
    """A line of the run's voice log: what was heard, by which channel, and what it did."""

    kind: str
    """speech_start, speech_end, keyword, keyword_rejected (the verifier took it for another
    word), utterance."""
    t: float
    channel: str
    text: str = ""
    action: str = ""
    readback: str = ""
    speech_end: float | None = None
    processing_s: float | None = None


def event_dict(event: VoiceEvent) -> dict[str, Any]:
    """A VoiceEvent as a plain dict for events.json."""
    return {"source": "voice", **{k: v for k, v in event.__dict__.items() if v not in (None, "")}}
