"""The built-in speed vocabulary: adverb phrases by tier, relative changes, number words and
units, and the regular-expression pieces of negation, half and double speed.

Plain data read by :class:`adverbnav.language.adverbs.SpeedLexicon`; a robot adds phrases
through its speed config (``words``), not here.
"""

from __future__ import annotations

from types import MappingProxyType

__all__ = [
    "ADVERBS",
    "COMPARATIVE_STRONG",
    "CRUISE_PHRASES",
    "DOUBLE",
    "FASTER",
    "HALF",
    "INTENSIFIERS",
    "NEGATED_VERB",
    "NEGATION",
    "NO_RUSH",
    "NUMBER_TOKEN",
    "NUMBER_WORDS",
    "SLOWER",
    "SLOW_DOWN",
    "SOFTENERS",
    "SPEED_UP",
    "STRONG",
    "UNITS",
    "UNIT_FACTORS",
    "WEAK",
]

ADVERBS: dict[str, str] = {}


def _add(tier: str, *phrases: str) -> None:
    for phrase in phrases:
        ADVERBS[phrase] = tier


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

CRUISE_PHRASES = (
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
INTENSIFIERS = (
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
SOFTENERS = (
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

SLOW_DOWN = (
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
SPEED_UP = (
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
STRONG = (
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
WEAK = (
    "a bit",
    "a little",
    "a little bit",
    "slightly",
    "somewhat",
    "a touch",
    "a tad",
    "gradually",
)

FASTER = ("faster", "quicker", "more quickly", "more rapidly", "more speed")
SLOWER = (
    "slower",
    "more slowly",
    "less fast",
    "less quickly",
    "more carefully",
    "more cautiously",
    "less speed",
)
COMPARATIVE_STRONG = ("much", "a lot", "way", "far", "significantly", "considerably")

NUMBER_WORDS = {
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
NUMBER_TOKEN = (
    r"(?:\d+(?:[.,]\d+)?|\.\d+|(?:zero|oh|one|two|three|four|five|six|seven|eight|nine|ten|eleven|"
    r"twelve|thirteen|fourteen|fifteen|sixteen|seventeen|eighteen|nineteen|twenty|thirty|forty|"
    r"fifty|sixty|seventy|eighty|ninety|hundred|point|and|a|an|half|quarter|[-\s])+)"
)
UNITS = {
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


UNIT_FACTORS = MappingProxyType(UNITS)
"""Unit phrase -> factor to m/s."""

NEGATION = r"(?:don't|do\s+not|dont|never|no\s+need\s+to|there's\s+no\s+need\s+to|you\s+don't\s+need\s+to|no\s+reason\s+to)"
NEGATED_VERB = r"(?:\s+(?:go|drive|move|be|ride|travel|roll|get|do|run|head|take\s+it))?"
NO_RUSH = (
    r"(?:no\s+(?:rush|hurry|need\s+(?:to|for)\s+(?:rush|hurry|speed))|there's\s+no\s+(?:rush|hurry)|"
    r"(?:don't|do\s+not|dont|never)\s+(?:rush|hurry|speed)|in\s+no\s+hurry)"
)
HALF = r"(?:at\s+)?(?:half|half\s+the)\s+(?:speed|pace|throttle)"
DOUBLE = r"(?:twice\s+as\s+(?:fast|quick|quickly)|(?:at\s+)?double\s+(?:the\s+)?(?:speed|pace))"
