"""Reading people: rewrite how people say an instruction into the phrasing the rules parser reads.

People do not talk like a grammar. Before the rules parser splits an instruction into legs,
this pass undoes, by kind, what speech adds around the instruction:

- corrections: "take the dirt road, no wait, use the gravel" keeps only the correction
  ("no wait", "actually (no)", "I mean", "or rather", "scratch that", "sorry", "make that");
- hedges and pleasantries: "maybe", "perhaps", "I think", "if you could" are dropped (hedges
  are noted), "thanks", "alright", "just" silently;
- a dog-like robot's commands: its name ("Rex, ..."), "heel", "sit", "good boy"; "sit/stay at X"
  means stop at X;
- lists: "1.", "2)", "- " and labels ("route:", "first:") become sentence breaks;
- ASR slips with one reading in a driving instruction: "rode" -> "road", "you sea" -> "you see",
  "tar mac" -> "tarmac", "too/for/won metres per second" -> two/four/one;
- numbers: "3,5" -> 3.5, "10,000" -> 10000, fractions ("1/2", "½", "1 1/2") -> decimals;
- avoid phrasing: "keep well clear of" -> "keep clear of", "give X a wide berth" -> "avoid X",
  "whilst" -> "while".

Each rewrite that changes what a word could mean is noted, so the Plan can say what was
assumed. The text in and out is lower case (NFKC, case-folded) with its punctuation kept.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Callable
from dataclasses import dataclass, field

__all__ = ["Reading", "prepare", "read"]

_FRACTIONS = {"½": 0.5, "¼": 0.25, "¾": 0.75, "⅓": 1 / 3, "⅔": 2 / 3, "⅛": 0.125}
_UNIT_START = (
    r"(?=\s*(?:m\s*/\s*s|mps|m/s|met(?:er|re)s?\b|km|kph|kmh|k/h|mph|mi/h|miles?\b|kilomet))"
)


@dataclass
class Reading:
    """The rewritten text and one sentence per assumption made while rewriting it."""

    text: str
    notes: list[str] = field(default_factory=list)

    def note(self, message: str) -> None:
        if message not in self.notes:
            self.notes.append(message)


def prepare(text: str) -> str:
    """NFKC, fraction characters as decimals, fraction slash and Unicode minus as ASCII."""
    for char, value in _FRACTIONS.items():
        text = re.sub(rf"(\d+)\s*{char}", lambda m, v=value: f"{int(m.group(1)) + v:g}", text)
        text = text.replace(char, f"{value:g}")
    text = unicodedata.normalize("NFKC", text)
    return text.replace("\u2044", "/").replace("\u2212", "-").replace("\u2013", "-")


def _numbers(text: str) -> str:
    def comma(m: re.Match[str]) -> str:
        whole, part = m.group(1), m.group(2)
        if len(part) == 3 and not whole.startswith("0"):
            return whole + part  # thousands: 10,000
        return f"{whole}.{part}"

    text = re.sub(r"(?<![\d.,])(\d+),(\d+)(?![\d,])", comma, text)

    def fraction(m: re.Match[str]) -> str:
        whole = int(m.group(1) or 0)
        den = int(m.group(3))
        return m.group(0) if den == 0 else f"{whole + int(m.group(2)) / den:g}"

    return re.sub(
        r"(?<![\d./])(?:(\d+)\s+)?(\d+)\s*/\s*(\d+)(?![\d/])" + _UNIT_START, fraction, text
    )


_HOMOPHONES = (
    (r"\brode\b", "road"),
    (r"\b(you|we|i)\s+sea\b", r"\1 see"),
    (r"\btar\s+mac\b", "tarmac"),
    (r"\b(?:too|to)\b" + _UNIT_START, "two"),
    (r"\bfor\b" + _UNIT_START, "four"),
    (r"\bwon\b" + _UNIT_START, "one"),
    (r"\bate\b" + _UNIT_START, "eight"),
)
_DOG_ALONE = re.compile(
    r"(?:^|(?<=[.!?;]))\s*(?:good\s+(?:boy|girl|dog)|sit|heel|stay|down|come\s+on(?:\s+(?:boy|girl|buddy|now))?|"
    r"(?:okay|ok|alright|all\s+right|right)\s+(?:then|buddy)?|thanks|thank\s+you|cheers|hiya|hi|hello|hey)"
    r"\s*(?=[.!?,;]|$)[.!?,;]*"
)
_HEDGES = (
    "maybe",
    "perhaps",
    "probably",
    "possibly",
    "i think",
    "i guess",
    "i suppose",
    "i'd say",
    "i would say",
    "if you could",
    "if that's okay",
    "if that's ok",
    "if that is okay",
    "if you don't mind",
    "kind of",
    "sort of",
)
_PLEASANTRIES = (
    r"here's\s+the\s+plan|here\s+is\s+the\s+plan|what\s+i'd\s+(?:love|like)\s+is\s+for\s+you\s+to|"
    r"what\s+i\s+want\s+is\s+for\s+you\s+to|i'd\s+(?:love|like)\s+for\s+you\s+to|i'd\s+(?:love|like)\s+you\s+to|"
    r"hey\s+there|alright|all\s+right|thanks|thank\s+you|cheers|just|you\s+can(?=\s+(?:speed|slow|go|drive|take|stop|turn|head|keep|continue|pick|move|use))|that's\s+where\s+you"
)
_CORRECTION = re.compile(
    r"\s*,?\s*\b(?:no\s+wait|wait\s+no|actually\s+no|i\s+mean|scratch\s+that|or\s+rather|make\s+that|"
    r"let\s+me\s+rephrase|correction)\b\s*,?\s*"
    r"|\s*,\s*(?:actually|rather|sorry|no|no\s+no|wait)\b\s*,?\s*(?=\w)"
)
_VERB_START = re.compile(
    r"(?:go|drive|take|use|keep|stay|stop|head|continue|follow|move|turn|slow|speed|ride|travel|"
    r"halt|park|walk|run|stick|switch|avoid|proceed|pick|make|get|cruise|roll)\b"
)


def _dog(text: str, reading: Reading, original: str, is_known: Callable[[str], bool]) -> str:
    name = re.match(r"\s*([A-Z][a-z]+)\s*[,!]", original)
    if name and not is_known(name.group(1).lower()):
        word = name.group(1).lower()
        text = re.sub(rf"^\s*{word}\s*[,!]\s*", "", text)
        reading.note(f"took '{word}' as the robot's name and ignored it")
    before = None
    while before != text:
        before = text
        text = _DOG_ALONE.sub(" ", text).strip()
    text = re.sub(r"\b(?:then\s+)?heel\b\s*[.!]?\s*$", "then stop.", text)
    text = re.sub(r"\b(?:sit|stay|wait)\s+(at|by|next\s+to|near|beside)\b", r"stop \1", text)
    return text


def _lists(text: str) -> str:
    text = re.sub(r"(?m)^\s*(?:[-*•]|\d+[.)])\s+", ". ", text)
    text = re.sub(r"(?<![\w.])\d+[.)]\s+(?=[a-z])", ". ", text)
    return re.sub(
        r"\b(?:route|steps?|directions?|instructions?|first|second|third|fourth|fifth|last|next)\s*:",
        ". ",
        text,
    )


def _hedges(text: str, reading: Reading) -> str:
    for hedge in _HEDGES:
        pattern = r"\b" + re.escape(hedge).replace(r"\ ", r"\s+") + r"\b\s*,?"
        if hedge.endswith(" of"):  # "kind of slowly" is a softener the speed lexicon reads
            pattern += r"(?!\s*(?:slow|quick|fast|gentl|careful|brisk|moderate|steadi))"
        if re.search(pattern, text):
            reading.note(f"ignored '{hedge}'")
            text = re.sub(pattern, " ", text)
    text = re.sub(r"\b(?:" + _PLEASANTRIES + r")\b\s*,?", " ", text)
    return re.sub(r"(^|[,.;!?]\s*)so\b\s*,?", r"\1", text)


def _corrections(
    text: str, reading: Reading, speed_span: Callable[[str], tuple[int, int] | None]
) -> str:
    for _ in range(4):
        match = _CORRECTION.search(text)
        if match is None:
            return text
        before, after = text[: match.start()], text[match.end() :]
        cut = max(before.rfind(ch) for ch in ",.;!?:") + 1
        prev = before[cut:]
        stop = re.search(r"[,.;!?]", after)
        fix = after[: stop.start()] if stop else after
        rest = after[len(fix) :]
        fix = re.sub(r"\s+instead\s*$", "", fix)
        if not prev.strip() or not fix.strip():
            text = before + " " + after
            continue
        said = speed_span(fix)
        old = speed_span(prev)
        if said is not None and said == (0, len(fix.strip())) and old is not None:
            new_prev = prev[: old[0]] + fix.strip() + prev[old[1] :]
        elif _VERB_START.match(fix.strip()):
            new_prev = " " + fix.strip()
        else:
            det = list(re.finditer(r"\b(?:the|a|an)\s", prev))
            start = det[-1].start() if det else prev.rstrip().rfind(" ") + 1
            new_prev = prev[:start] + fix.strip()
        reading.note(f"took '{fix.strip()}' as a correction of '{prev.strip()}'")
        text = before[:cut] + new_prev + rest
    return text


def _avoid_phrasing(text: str) -> str:
    text = re.sub(r"\bwhilst\b", "while", text)
    text = re.sub(
        r"\b(keep|stay|steer|keeping|staying|steering)\s+(?:well|far|way|very|nicely|good\s+and)\s+"
        r"(clear\s+of|away\s+from|off)\b",
        r"\1 \2",
        text,
    )
    return re.sub(
        r"\bgive\s+((?:the\s+|a\s+|an\s+)?[\w' ]+?)\s+a\s+(?:wide|good|big|broad)\s+berth\b",
        r"avoid \1",
        text,
    )


def read(
    text: str,
    is_known: Callable[[str], bool] = lambda word: False,
    speed_span: Callable[[str], tuple[int, int] | None] = lambda text: None,
) -> Reading:
    """Rewrite ``text`` for the rules parser; ``is_known(word)`` says a word is vocabulary
    (not a name) and ``speed_span(text)`` gives the span of the first speed mention."""
    original = prepare(text)
    reading = Reading(original.casefold().replace("\u2019", "'").replace("\u2018", "'"))
    out = _lists(reading.text)
    out = _numbers(out)
    for pattern, repl in _HOMOPHONES:
        new = re.sub(pattern, repl, out)
        if new != out:
            word = re.search(pattern, out)
            reading.note(
                f"read '{' '.join(word.group(0).split())}' as '{re.sub(pattern, repl, word.group(0))}'"
            )
            out = new
    out = _dog(out, reading, original.strip(), is_known)
    out = _corrections(out, reading, speed_span)
    out = _hedges(out, reading)
    out = _avoid_phrasing(out)
    reading.text = re.sub(r"\s+([,.;!?])", r"\1", re.sub(r"[ \t]+", " ", out)).strip()
    return reading
