"""Adverbs and numbers -> speed caps (m/s), with configurable tiers.

Five tiers, slowest first, and a cruise speed used when nothing about speed is said
(defaults for a 1/10 RC car, the figures of DESIGN.md):

    very_slow 0.75 | slow 1.5 | moderate 2.0 | fast 3.0 | very_fast 4.0 | cruise 3.0

A mention is one of
- an adverb phrase ("briskly", "at a moderate speed"), optionally intensified ("very
  slowly" -> one tier further out) or softened ("a bit slowly" -> one tier toward moderate);
- a relative change ("slow down" -> the slow tier, "slow down a lot" -> very slow,
  "slow down a bit" / "slower" -> one tier below the current speed, "speed up" -> fast);
- a number with a unit ("2 m/s", "two point five meters per second", "5 km/h", "3 mph").
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from adverbnav.language.speed_config import (
    DEFAULT_MAX_SPEED,
    TIER_ORDER,
    SpeedConfig,
    load_speed_config,
)
from adverbnav.language.speed_words import (
    ADVERBS,
    COMPARATIVE_STRONG,
    CRUISE_PHRASES,
    DOUBLE,
    FASTER,
    HALF,
    INTENSIFIERS,
    NEGATED_VERB,
    NEGATION,
    NO_RUSH,
    NUMBER_TOKEN,
    NUMBER_WORDS,
    SLOW_DOWN,
    SLOWER,
    SOFTENERS,
    SPEED_UP,
    STRONG,
    UNIT_FACTORS,
    UNITS,
    WEAK,
)

__all__ = [
    "DEFAULT_MAX_SPEED",
    "TIER_ORDER",
    "UNIT_FACTORS",
    "SpeedConfig",
    "SpeedLexicon",
    "SpeedMention",
    "load_speed_config",
    "parse_number",
]

_TO_NUMBER = re.compile(r"[\s,]*(?:(?:down|up)\s+)?(?:to\s+)?")
"""What may stand between a change of speed and the number it goes to."""


def parse_number(text: str) -> float | None:
    """'2.5' -> 2.5, 'two point five' -> 2.5, 'one and a half' -> 1.5, 'half a' -> 0.5."""
    text = text.strip().replace(",", ".")
    try:
        value = float(text)
        return value if math.isfinite(value) else None
    except ValueError:
        pass
    words = [w for w in re.split(r"[\s-]+", text) if w]
    if not words:
        return None
    if words[0] == "half" or words == ["a", "half"]:
        return 0.5
    if words[0] == "quarter":
        return 0.25
    total = 0.0
    current = 0.0
    seen_digit = False
    i = 0
    while i < len(words):
        word = words[i]
        if word in ("a", "an") and i + 1 < len(words) and words[i + 1] in ("half", "quarter"):
            i += 1
            continue
        if word == "point":
            digits = ""
            for rest in words[i + 1 :]:
                if rest in NUMBER_WORDS and NUMBER_WORDS[rest] < 10 and rest not in ("a", "an"):
                    digits += str(NUMBER_WORDS[rest])
                else:
                    break
            if not digits:
                return None
            return total + current + float("0." + digits)
        if word == "and":
            i += 1
            continue
        if word == "half":
            return total + current + 0.5 if seen_digit else None
        if word == "quarter":
            return total + current + 0.25 if seen_digit else None
        if word == "hundred":
            current = max(current, 1.0) * 100
        elif word in NUMBER_WORDS:
            if word in ("a", "an") and seen_digit:
                return None
            current += NUMBER_WORDS[word]
            seen_digit = True
        else:
            return None
        i += 1
    return total + current if seen_digit else None


@dataclass(frozen=True)
class SpeedMention:
    """A speed said in the text: the cap in m/s, the words (None if numeric), and their span."""

    speed: float
    adverb: str | None
    start: int
    end: int


def _alternation(phrases: list[str] | tuple[str, ...]) -> str:
    ordered = sorted(set(phrases), key=len, reverse=True)
    return "|".join(re.escape(p).replace(r"\ ", r"\s+") for p in ordered)


class SpeedLexicon:
    """Finds speed mentions in lower-cased text and turns them into m/s for one robot."""

    def __init__(self, config: SpeedConfig | None = None) -> None:
        self.config = config or SpeedConfig()
        self._adverbs = dict(ADVERBS)
        self._adverbs.update(self.config.words)
        intens = _alternation(INTENSIFIERS)
        soft = _alternation(SOFTENERS)
        strong = _alternation(STRONG)
        weak = _alternation(WEAK)
        cstrong = _alternation(COMPARATIVE_STRONG)
        units = _alternation(list(UNITS))
        b = r"(?<![\w'])"
        e = r"(?![\w'])"
        fast_words = [p for p, t in self._adverbs.items() if t in ("fast", "very_fast")]
        fast = _alternation(fast_words + list(SPEED_UP))
        patterns = [
            ("number", rf"{b}(?P<num>{NUMBER_TOKEN}?)\s*(?P<unit>{units}){e}"),
            (
                "negated",
                rf"{b}{NEGATION}{NEGATED_VERB}\s+(?P<too>too\s+|so\s+|very\s+)?(?:{fast}){e}",
            ),
            ("no_rush", rf"{b}{NO_RUSH}{e}"),
            ("half", rf"{b}{HALF}{e}"),
            ("double", rf"{b}{DOUBLE}{e}"),
            (
                "slow_down",
                rf"{b}(?P<rel>{_alternation(SLOW_DOWN)})(?:\s+(?:(?P<strong>{strong})|(?P<weak>{weak})))?{e}",
            ),
            (
                "speed_up",
                rf"{b}(?P<rel>{_alternation(SPEED_UP)})(?:\s+(?:(?P<strong>{strong})|(?P<weak>{weak})))?{e}",
            ),
            ("weak_slow_down", rf"{b}(?P<weak>{weak})\s+(?P<rel>{_alternation(SLOW_DOWN)}){e}"),
            (
                "faster",
                rf"{b}(?:(?P<strong>{cstrong})\s+|(?:{weak})\s+)?(?P<rel>{_alternation(FASTER)}){e}",
            ),
            (
                "slower",
                rf"{b}(?:(?P<strong>{cstrong})\s+|(?:{weak})\s+)?(?P<rel>{_alternation(SLOWER)}){e}",
            ),
            (
                "cruise",
                rf"{b}(?:at\s+|at\s+your\s+|at\s+the\s+|your\s+|the\s+)?(?P<rel>{_alternation(CRUISE_PHRASES)}){e}",
            ),
            (
                "adverb",
                rf"{b}(?:(?P<int>{intens})\s+|(?P<soft>{soft})\s+)?(?P<adv>{_alternation(list(self._adverbs))}){e}",
            ),
        ]
        self._regex = re.compile(
            "|".join(
                f"(?P<{name}>{body.replace('(?P<', f'(?P<{name}_')})" for name, body in patterns
            )
        )
        self._kinds = [name for name, _ in patterns]

    # -- tiers ------------------------------------------------------------------------------
    def _speed(self, tier: str) -> float:
        return self.config.tier(tier)

    def _shift(self, current: float, steps: int) -> float:
        speeds = [self._speed(t) for t in TIER_ORDER]
        if steps < 0:
            lower = [s for s in speeds if s < current - 1e-9]
            return lower[max(len(lower) + steps, 0)] if lower else speeds[0]
        higher = [s for s in speeds if s > current + 1e-9]
        return higher[min(steps - 1, len(higher) - 1)] if higher else speeds[-1]

    def _now(self, current: float | None) -> float:
        return self.config.cruise if current is None else current

    def _tier_index(self, tier: str) -> int:
        return TIER_ORDER.index(tier)

    # -- matching ---------------------------------------------------------------------------
    def find_all(self, text: str, current: float | None = None) -> list[SpeedMention]:
        """Every speed mention in ``text`` (lower case), each relative to the one before it."""
        mentions: list[SpeedMention] = []
        now = current
        for match in self._regex.finditer(text):
            mention = self._interpret(match, now)
            if mention is not None:
                mentions.append(mention)
                now = mention.speed
        return mentions

    def find(self, text: str, current: float | None = None) -> SpeedMention | None:
        """The first speed mention in ``text``, or None. A change followed by the number it
        goes to ("drop your speed to 1 metre per second") is that number, not the change."""
        mentions = self.find_all(text, current)
        if not mentions:
            return None
        first = mentions[0]
        goes_to = len(mentions) > 1 and mentions[1].adverb is None and first.adverb is not None
        if goes_to and _TO_NUMBER.fullmatch(text[first.end : mentions[1].start]):
            return mentions[1]
        return first

    def _interpret(self, match: re.Match[str], current: float | None) -> SpeedMention | None:
        """Turn one match into a speed; ``current`` is None when no speed was set before."""
        kind = match.lastgroup
        if kind is None:
            return None
        groups = {
            k[len(kind) + 1 :]: v
            for k, v in match.groupdict().items()
            if k.startswith(kind + "_") and v is not None
        }
        words = " ".join(match.group(0).split())
        start, end = match.span()
        if kind == "number":
            raw = groups.get("num", "").strip()
            value = parse_number(raw) if raw else None
            if value is None:
                return None
            unit = " ".join(groups["unit"].split())
            speed = value * UNITS[unit]
            start = match.start(f"{kind}_num") + (
                len(match.group(f"{kind}_num")) - len(match.group(f"{kind}_num").lstrip())
            )
            return SpeedMention(speed=round(speed, 3), adverb=None, start=start, end=end)
        if kind in ("negated", "no_rush"):
            tier = "moderate" if "too" in groups else "slow"
            return SpeedMention(speed=self._speed(tier), adverb=words, start=start, end=end)
        if kind == "half":
            return SpeedMention(
                speed=round(self._now(current) / 2, 3), adverb=words, start=start, end=end
            )
        if kind == "double":
            speed = min(self._now(current) * 2, self.config.max_speed)
            return SpeedMention(speed=round(speed, 3), adverb=words, start=start, end=end)
        if kind in ("slow_down", "weak_slow_down"):
            if "strong" in groups:
                speed = self._speed("very_slow")
            elif "weak" in groups:
                speed = self._shift(self._now(current), -1)
            else:
                slow = self._speed("slow")
                speed = (
                    slow if current is None or current > slow + 1e-9 else self._shift(current, -1)
                )
            return SpeedMention(speed=speed, adverb=words, start=start, end=end)
        if kind == "speed_up":
            if "strong" in groups:
                speed = self._speed("very_fast")
            elif "weak" in groups:
                speed = self._shift(self._now(current), 1)
            else:
                fast = self._speed("fast")
                speed = (
                    fast if current is None or current < fast - 1e-9 else self._shift(current, 1)
                )
            return SpeedMention(speed=speed, adverb=words, start=start, end=end)
        if kind in ("faster", "slower"):
            steps = 2 if "strong" in groups else 1
            speed = self._shift(self._now(current), steps if kind == "faster" else -steps)
            return SpeedMention(speed=speed, adverb=words, start=start, end=end)
        if kind == "cruise":
            return SpeedMention(speed=self.config.cruise, adverb=words, start=start, end=end)
        adverb = " ".join(groups["adv"].split())
        tier = self._adverbs[adverb]
        index = self._tier_index(tier)
        if "int" in groups:
            if index < 2:
                index = max(index - 1, 0)
            elif index > 2:
                index = min(index + 1, len(TIER_ORDER) - 1)
        elif "soft" in groups and groups["soft"].strip() != "moderately":
            index += (index < 2) - (index > 2)
        return SpeedMention(
            speed=self._speed(TIER_ORDER[index]), adverb=words, start=start, end=end
        )

    def speed_of(self, phrase: str, current: float | None = None) -> float | None:
        """Speed of a phrase on its own ('briskly' -> 3.0), e.g. from an LLM's answer."""
        mention = self.find(" ".join(phrase.lower().split()), current)
        return mention.speed if mention else None
