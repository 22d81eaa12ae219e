"""The Plan: the contract between the language front end and the navigator.

A Plan is an ordered list of legs. Each leg names the terrains to prefer (most preferred
first), the terrains to stay off, the speed cap in m/s with the adverb it came from, and the
landmark whose sighting ends the leg. When the last leg has a landmark, the robot stops there.
Phrases are kept as the speaker said them (lower case, articles dropped), so the segmenter gets
free text and nothing is forced into a fixed class list.
"""

from __future__ import annotations

import json
import math
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from adverbnav.errors import PlanError

__all__ = ["MAX_SPEED_MPS", "Leg", "Plan", "normalize_phrase"]

MAX_SPEED_MPS = 50.0
_ARTICLES = {"the", "a", "an"}


def normalize_phrase(text: str) -> str:
    """Lower-case a phrase, squeeze whitespace and drop the articles 'the', 'a', 'an'."""
    words = [w for w in text.lower().split() if w not in _ARTICLES]
    return " ".join(words)


def _clean_phrase(value: Any, field: str) -> str:
    if not isinstance(value, str):
        raise ValueError(f"{field} must be text")
    phrase = normalize_phrase(value)
    if not phrase:
        raise ValueError(f"{field} must not be empty")
    return phrase


class Leg(BaseModel):
    """One stretch of driving: where to drive, how fast, and what ends it."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    terrain: list[str] = Field(
        default_factory=list, description="Preferred terrains, most preferred first."
    )
    avoid: list[str] = Field(default_factory=list, description="Terrains to stay off.")
    speed: float = Field(description="Speed cap in m/s.", gt=0.0, le=MAX_SPEED_MPS)
    adverb: str | None = Field(
        default=None, description="The word(s) the speed came from; null if carried or numeric."
    )
    until: str | None = Field(
        default=None, description="Landmark whose sighting ends the leg; null for none."
    )
    turn: Literal["left", "right"] | None = Field(
        default=None, description="Branch to take at the leg's next fork; null: keep heading."
    )

    @field_validator("terrain", "avoid", mode="before")
    @classmethod
    def _phrases(cls, value: Any, info: Any) -> list[str]:
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list | tuple):
            raise ValueError("must be a list of phrases")
        phrases: list[str] = []
        for item in value:
            phrase = _clean_phrase(item, info.field_name)
            if phrase not in phrases:
                phrases.append(phrase)
        return phrases

    @field_validator("until", "adverb", mode="before")
    @classmethod
    def _optional_phrase(cls, value: Any, info: Any) -> str | None:
        if value is None:
            return None
        return (
            _clean_phrase(value, info.field_name)
            if info.field_name == "until"
            else (" ".join(str(value).lower().split()) or None)
        )

    @field_validator("speed", mode="before")
    @classmethod
    def _finite(cls, value: Any) -> Any:
        if isinstance(value, bool):
            raise ValueError("must be a number")
        if isinstance(value, int | float) and not math.isfinite(value):
            raise ValueError("must be a finite number")
        return value

    def readback(self, index: int) -> str:
        """One sentence a person can check: 'Leg 1: asphalt road at 3.0 m/s (briskly) ...'."""
        where = " or ".join(self.terrain) if self.terrain else "any terrain"
        text = f"Leg {index}: {where} at {self.speed:.1f} m/s"
        if self.adverb:
            text += f" ({self.adverb})"
        if self.avoid:
            text += ", avoiding " + " and ".join(self.avoid)
        if self.turn:
            text += f", keeping {self.turn} at the next fork"
        if self.until:
            text += f" until you see '{self.until}'"
        return text


class Plan(BaseModel):
    """An ordered list of legs; the last leg's ``until``, if any, is where the robot stops."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    legs: list[Leg] = Field(min_length=1, description="Legs in driving order.")
    warnings: list[str] = Field(
        default_factory=list, description="What the parser assumed or ignored, one sentence each."
    )

    @classmethod
    def from_dict(cls, data: Any) -> Plan:
        """Validate a plain dict; a broken field raises PlanError naming it."""
        return cls.model_validate(data)

    @classmethod
    def model_validate(cls, obj: Any, **kwargs: Any) -> Plan:
        """Pydantic's entry point, kept on the documented path: a broken field raises
        PlanError naming it (as ``from_dict`` does), never a raw ValidationError."""
        try:
            return super().model_validate(obj, **kwargs)
        except ValidationError as exc:
            raise PlanError(_describe(exc)) from None

    @classmethod
    def model_validate_json(cls, json_data: str | bytes, **kwargs: Any) -> Plan:
        """As ``from_json``: bad JSON or a broken field raises PlanError."""
        try:
            return super().model_validate_json(json_data, **kwargs)
        except ValidationError as exc:
            raise PlanError(_describe(exc)) from None

    @classmethod
    def from_json(cls, text: str) -> Plan:
        """Parse and validate JSON text; bad JSON or a broken field raises PlanError."""
        try:
            data = json.loads(text)
        except (json.JSONDecodeError, TypeError) as exc:
            raise PlanError(
                f"The plan is not valid JSON ({exc}); give a JSON object with 'legs'."
            ) from None
        return cls.from_dict(data)

    def to_dict(self) -> dict[str, Any]:
        return self.model_dump(mode="json")

    def to_json(self, indent: int | None = None) -> str:
        """JSON with the contract's field order; one line unless ``indent`` is given."""
        return json.dumps(self.to_dict(), indent=indent, ensure_ascii=False)

    def readback(self) -> str:
        """The plan as lines a person can check, one per leg, plus where it stops."""
        lines = [leg.readback(i + 1) for i, leg in enumerate(self.legs)]
        last = self.legs[-1]
        lines.append(f"Then stop at '{last.until}'." if last.until else "Then keep going.")
        lines.extend(f"Note: {warning}" for warning in self.warnings)
        return "\n".join(lines)

    @staticmethod
    def json_schema() -> dict[str, Any]:
        return Plan.model_json_schema()


def _describe(exc: ValidationError) -> str:
    first = exc.errors()[0]
    where = ".".join(str(part) for part in first["loc"]) or "plan"
    message = first["msg"].rstrip(".")
    more = len(exc.errors()) - 1
    tail = f" (and {more} more problem{'s' if more > 1 else ''})" if more else ""
    return f"Invalid plan: field '{where}': {message}{tail}; fix that field and try again."
