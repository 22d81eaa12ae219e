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
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from adverbnav.errors import ConfigError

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

TIER_ORDER = ("very_slow", "slow", "moderate", "fast", "very_fast")
_DEFAULT_TIERS = {"very_slow": 0.75, "slow": 1.5, "moderate": 2.0, "fast": 3.0, "very_fast": 4.0}
DEFAULT_MAX_SPEED = 4.0


@dataclass(frozen=True)
class SpeedConfig:
    """Speed tiers of one robot; every value in m/s."""

    cruise: float = 3.0
    """Speed when the instruction says nothing about speed (m/s)."""
    tiers: MappingProxyType = field(default_factory=lambda: MappingProxyType(dict(_DEFAULT_TIERS)))
    """Tier name -> speed (m/s), for the names in TIER_ORDER."""
    words: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    """Extra adverb phrases -> tier name, added to the built-in lexicon."""
    max_speed: float = DEFAULT_MAX_SPEED
    """The robot's top speed (m/s): a said speed above it is an error, not a plan."""

    def tier(self, name: str) -> float:
        return float(self.tiers[name])


_MAX_CONFIG_BYTES = 1 << 20


def _table(data: dict, key: str, source: Path) -> dict:
    """The sub-table ``key`` of a config (empty when absent); anything else is one sentence."""
    value = data.get(key)
    if value is None:
        return {}
    if not isinstance(value, dict):
        example = "slow = 1.2" if key == "tiers" else '"crawl" = "very_slow"'
        raise ConfigError(
            f"'{key}' in {source} must be a table like [{key}] {example}, not {value!r}."
        )
    return value


def _check_speed(value: Any, key: str, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"'{key}' in {source} must be a number of m/s, not {value!r}.")
    if not 0 < value <= 50:
        raise ConfigError(f"'{key}' in {source} must be between 0 and 50 m/s, not {value}.")
    return float(value)


def load_speed_config(path: str | Path | None = None) -> SpeedConfig:
    """Read tiers from a TOML or YAML file (keys: cruise, tiers, words); None gives the defaults.

    A file may hold the settings at its top level or under a ``[speed]`` table.
    """
    if path is None:
        return SpeedConfig()
    source = Path(path)
    if not source.is_file():
        raise ConfigError(
            f"The config file '{source}' does not exist; give the path of a TOML or YAML file."
        )
    if source.stat().st_size > _MAX_CONFIG_BYTES:
        raise ConfigError(
            f"The config file '{source}' is larger than {_MAX_CONFIG_BYTES // 1024} KiB; "
            "give a file of speed settings."
        )
    text = source.read_text(encoding="utf-8", errors="replace")
    try:
        if source.suffix.lower() == ".toml":
            data = tomllib.loads(text)
        else:
            import yaml

            data = yaml.safe_load(text) or {}
    except Exception as exc:  # both parsers raise their own error families
        from adverbnav.inputs import parse_reason

        reason = parse_reason(exc)
        raise ConfigError(
            f"The config file '{source}' cannot be parsed ({reason}); fix its syntax."
        ) from None
    if not isinstance(data, dict):
        raise ConfigError(f"The config file '{source}' must hold a table of settings.")
    data = data.get("speed", data)
    if not isinstance(data, dict):
        raise ConfigError(
            f"'speed' in {source} must be a table of cruise, tiers, words and max_speed, "
            f"not {data!r}."
        )
    unknown = set(data) - {"cruise", "tiers", "words", "max_speed"}
    if unknown:
        raise ConfigError(
            f"Unknown key '{sorted(unknown, key=str)[0]}' in {source}; the speed settings are "
            "cruise, tiers, words and max_speed."
        )
    tiers = dict(_DEFAULT_TIERS)
    for key, value in _table(data, "tiers", source).items():
        if key not in TIER_ORDER:
            raise ConfigError(
                f"Unknown tier '{key}' in {source}; tiers are {', '.join(TIER_ORDER)}."
            )
        tiers[key] = _check_speed(value, f"tiers.{key}", str(source))
    ordered = [tiers[name] for name in TIER_ORDER]
    if ordered != sorted(ordered) or len(set(ordered)) != len(ordered):
        raise ConfigError(f"The tiers in {source} must increase from very_slow to very_fast.")
    words = {}
    for phrase, tier in _table(data, "words", source).items():
        if not isinstance(tier, str) or tier not in TIER_ORDER:
            raise ConfigError(
                f"Word '{phrase}' in {source} maps to unknown tier {tier!r}; "
                f"use one of {', '.join(TIER_ORDER)}."
            )
        key = " ".join(str(phrase).lower().split())
        if not key or len(key) > 100:
            raise ConfigError(
                f"Word {phrase!r} in {source} must be a phrase of 1 to 100 characters."
            )
        words[key] = tier
    cruise = _check_speed(data.get("cruise", 3.0), "cruise", str(source))
    top = max(DEFAULT_MAX_SPEED, *tiers.values(), cruise)
    max_speed = _check_speed(data.get("max_speed", top), "max_speed", str(source))
    if max(*tiers.values(), cruise) > max_speed:
        raise ConfigError(
            f"The tiers and cruise in {source} must not exceed max_speed ({max_speed:g} m/s)."
        )
    return SpeedConfig(
        cruise=cruise,
        tiers=MappingProxyType(tiers),
        words=MappingProxyType(words),
        max_speed=max_speed,
    )


# ---------------------------------------------------------------------------------------------
# Lexicon

_ADVERBS: dict[str, str] = {}


def _add(tier: str, *phrases: str) -> None:
    for phrase in phrases:
        _ADVERBS[phrase] = tier


_add(
    "very_slow",
    "crawl",
    "crawling",
    "at a crawl",
    "at a snail's pace",
    "at a snails pace",
    "snail's pace",
    "inch along",
    "inching along",
    "inch forward",
    "dead slow",
    "as slowly as possible",
    "as slow as possible",
    "as slowly as you can",
    "as slow as you can",
    "at minimum speed",
    "at the lowest speed",
    "barely moving",
    "at walking pace",
    "at a walking pace",
)
_add(
    "slow",
    "slowly",
    "slow",
    "carefully",
    "cautiously",
    "gently",
    "leisurely",
    "unhurriedly",
    "gingerly",
    "with care",
    "with caution",
    "take it easy",
    "at a slow pace",
    "at a slow speed",
    "at low speed",
    "at a low speed",
    "slow speed",
    "low speed",
    "calmly",
    "softly",
    "easy",
    "slower speed",
    "lazily",
    "nice and slow",
    "nice and slowly",
    "nice and easy",
    "nice and gently",
    "slow and steady",
)
_add(
    "moderate",
    "moderately",
    "at a moderate speed",
    "at a moderate pace",
    "at moderate speed",
    "moderate speed",
    "moderate pace",
    "steadily",
    "at a steady pace",
    "at a steady speed",
    "steady pace",
    "at medium speed",
    "at a medium speed",
    "medium speed",
    "at an average speed",
    "at a reasonable speed",
    "at a reasonable pace",
    "not too fast",
    "not too quickly",
    "at an easy pace",
    "at an even pace",
    "at a comfortable speed",
    "comfortably",
)
_add(
    "fast",
    "quickly",
    "fast",
    "briskly",
    "rapidly",
    "swiftly",
    "speedily",
    "quick",
    "hurriedly",
    "in a hurry",
    "at a good clip",
    "at a brisk pace",
    "at high speed",
    "at a high speed",
    "high speed",
    "at a fast pace",
    "at speed",
    "brisk",
    "rapid",
    "promptly",
    "zippily",
    "nice and fast",
    "sharpish",
    "pronto",
    "on the double",
    "nice and quick",
    "nice and quickly",
    "speed along",
    "zoom",
    "zoom along",
    "race",
    "race along",
    "zip along",
    "hurry along",
    "dash",
)
_add("moderate", "trot", "trotting", "at a trot", "jog", "jogging", "at a jog")
_add("fast", "run", "running", "gallop", "galloping", "sprint", "at a run")
_add(
    "very_fast",
    "as fast as possible",
    "as fast as you can",
    "as quickly as possible",
    "as quickly as you can",
    "at full speed",
    "full speed",
    "at top speed",
    "top speed",
    "at maximum speed",
    "at max speed",
    "max speed",
    "maximum speed",
    "full throttle",
    "flat out",
    "at full throttle",
    "like the wind",
    "at breakneck speed",
    "full tilt",
    "at full tilt",
    "very rapidly",
)

_CRUISE_PHRASES = (
    "normally",
    "as usual",
    "as normal",
    "at normal speed",
    "normal speed",
    "usual speed",
    "cruising speed",
    "cruise speed",
    "regular speed",
    "normal pace",
    "usual pace",
    "default speed",
)
_INTENSIFIERS = (
    "very",
    "really",
    "extremely",
    "super",
    "incredibly",
    "exceptionally",
    "ultra",
    "so",
    "real",
)
_SOFTENERS = (
    "a bit",
    "a little",
    "a little bit",
    "slightly",
    "somewhat",
    "fairly",
    "rather",
    "kind of",
    "moderately",
    "reasonably",
)

_SLOW_DOWN = (
    "slow down",
    "slow it down",
    "slow yourself down",
    "slowdown",
    "reduce speed",
    "reduce your speed",
    "reduce the speed",
    "decrease speed",
    "decrease your speed",
    "lower your speed",
    "lower the speed",
    "decelerate",
    "ease off",
    "ease up",
    "back off",
    "ease off the throttle",
    "brake",
    "cut your speed",
    "cut the speed",
    "drop your speed",
    "drop the speed",
    "throttle back",
    "take it slower",
)
_SPEED_UP = (
    "speed up",
    "speed it up",
    "accelerate",
    "pick up speed",
    "pick up the speed",
    "pick up the pace",
    "pick up your speed",
    "pick up the pace",
    "increase speed",
    "increase your speed",
    "increase the speed",
    "raise your speed",
    "hurry up",
    "hurry",
    "step on it",
    "get moving",
    "rush",
)
_STRONG = (
    "a lot",
    "a great deal",
    "a good deal",
    "significantly",
    "considerably",
    "drastically",
    "dramatically",
    "way down",
    "substantially",
    "much",
    "heavily",
    "hard",
    "right down",
)
_WEAK = (
    "a bit",
    "a little",
    "a little bit",
    "slightly",
    "somewhat",
    "a touch",
    "a tad",
    "gradually",
)

_FASTER = ("faster", "quicker", "more quickly", "more rapidly", "more speed")
_SLOWER = (
    "slower",
    "more slowly",
    "less fast",
    "less quickly",
    "more carefully",
    "more cautiously",
    "less speed",
)
_COMPARATIVE_STRONG = ("much", "a lot", "way", "far", "significantly", "considerably")

_NUMBER_WORDS = {
    "zero": 0,
    "oh": 0,
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
    "eleven": 11,
    "twelve": 12,
    "thirteen": 13,
    "fourteen": 14,
    "fifteen": 15,
    "sixteen": 16,
    "seventeen": 17,
    "eighteen": 18,
    "nineteen": 19,
    "twenty": 20,
    "thirty": 30,
    "forty": 40,
    "fifty": 50,
    "sixty": 60,
    "seventy": 70,
    "eighty": 80,
    "ninety": 90,
    "a": 1,
    "an": 1,
}
_NUMBER_TOKEN = (
    r"(?:\d+(?:[.,]\d+)?|\.\d+|(?:zero|oh|one|two|three|four|five|six|seven|eight|nine|ten|eleven|"
    r"twelve|thirteen|fourteen|fifteen|sixteen|seventeen|eighteen|nineteen|twenty|thirty|forty|"
    r"fifty|sixty|seventy|eighty|ninety|hundred|point|and|a|an|half|quarter|[-\s])+)"
)
_UNITS = {
    "mps": 1.0,
    "m/s": 1.0,
    "m / s": 1.0,
    "ms-1": 1.0,
    "m s-1": 1.0,
    "meters per second": 1.0,
    "metres per second": 1.0,
    "meter per second": 1.0,
    "metre per second": 1.0,
    "meters a second": 1.0,
    "metres a second": 1.0,
    "meter a second": 1.0,
    "metre a second": 1.0,
    "m per s": 1.0,
    "m per second": 1.0,
    "meters/second": 1.0,
    "metres/second": 1.0,
    "meters per sec": 1.0,
    "metres per sec": 1.0,
    "km/h": 1 / 3.6,
    "kmh": 1 / 3.6,
    "kph": 1 / 3.6,
    "km per hour": 1 / 3.6,
    "km/hr": 1 / 3.6,
    "kilometers per hour": 1 / 3.6,
    "kilometres per hour": 1 / 3.6,
    "kilometers an hour": 1 / 3.6,
    "kilometres an hour": 1 / 3.6,
    "kilometer per hour": 1 / 3.6,
    "kilometre per hour": 1 / 3.6,
    "clicks": 1 / 3.6,
    "k/h": 1 / 3.6,
    "mph": 0.44704,
    "miles per hour": 0.44704,
    "miles an hour": 0.44704,
    "mile per hour": 0.44704,
    "mile an hour": 0.44704,
    "mi/h": 0.44704,
}


UNIT_FACTORS = MappingProxyType(_UNITS)
"""Unit phrase -> factor to m/s."""

_NEGATION = r"(?:don't|do\s+not|dont|never|no\s+need\s+to|there's\s+no\s+need\s+to|you\s+don't\s+need\s+to|no\s+reason\s+to)"
_NEGATED_VERB = r"(?:\s+(?:go|drive|move|be|ride|travel|roll|get|do|run|head|take\s+it))?"
_NO_RUSH = (
    r"(?:no\s+(?:rush|hurry|need\s+(?:to|for)\s+(?:rush|hurry|speed))|there's\s+no\s+(?:rush|hurry)|"
    r"(?:don't|do\s+not|dont|never)\s+(?:rush|hurry|speed)|in\s+no\s+hurry)"
)
_HALF = r"(?:at\s+)?(?:half|half\s+the)\s+(?:speed|pace|throttle)"
_DOUBLE = r"(?:twice\s+as\s+(?:fast|quick|quickly)|(?:at\s+)?double\s+(?:the\s+)?(?:speed|pace))"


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
                if rest in _NUMBER_WORDS and _NUMBER_WORDS[rest] < 10 and rest not in ("a", "an"):
                    digits += str(_NUMBER_WORDS[rest])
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
        elif word in _NUMBER_WORDS:
            if word in ("a", "an") and seen_digit:
                return None
            current += _NUMBER_WORDS[word]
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
        self._adverbs = dict(_ADVERBS)
        self._adverbs.update(self.config.words)
        intens = _alternation(_INTENSIFIERS)
        soft = _alternation(_SOFTENERS)
        strong = _alternation(_STRONG)
        weak = _alternation(_WEAK)
        cstrong = _alternation(_COMPARATIVE_STRONG)
        units = _alternation(list(_UNITS))
        b = r"(?<![\w'])"
        e = r"(?![\w'])"
        fast_words = [p for p, t in self._adverbs.items() if t in ("fast", "very_fast")]
        fast = _alternation(fast_words + list(_SPEED_UP))
        patterns = [
            ("number", rf"{b}(?P<num>{_NUMBER_TOKEN}?)\s*(?P<unit>{units}){e}"),
            (
                "negated",
                rf"{b}{_NEGATION}{_NEGATED_VERB}\s+(?P<too>too\s+|so\s+|very\s+)?(?:{fast}){e}",
            ),
            ("no_rush", rf"{b}{_NO_RUSH}{e}"),
            ("half", rf"{b}{_HALF}{e}"),
            ("double", rf"{b}{_DOUBLE}{e}"),
            (
                "slow_down",
                rf"{b}(?P<rel>{_alternation(_SLOW_DOWN)})(?:\s+(?:(?P<strong>{strong})|(?P<weak>{weak})))?{e}",
            ),
            (
                "speed_up",
                rf"{b}(?P<rel>{_alternation(_SPEED_UP)})(?:\s+(?:(?P<strong>{strong})|(?P<weak>{weak})))?{e}",
            ),
            ("weak_slow_down", rf"{b}(?P<weak>{weak})\s+(?P<rel>{_alternation(_SLOW_DOWN)}){e}"),
            (
                "faster",
                rf"{b}(?:(?P<strong>{cstrong})\s+|(?:{weak})\s+)?(?P<rel>{_alternation(_FASTER)}){e}",
            ),
            (
                "slower",
                rf"{b}(?:(?P<strong>{cstrong})\s+|(?:{weak})\s+)?(?P<rel>{_alternation(_SLOWER)}){e}",
            ),
            (
                "cruise",
                rf"{b}(?:at\s+|at\s+your\s+|at\s+the\s+|your\s+|the\s+)?(?P<rel>{_alternation(_CRUISE_PHRASES)}){e}",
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
        """The first speed mention in ``text``, or None."""
        mentions = self.find_all(text, current)
        return mentions[0] if mentions else None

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
            speed = value * _UNITS[unit]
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
