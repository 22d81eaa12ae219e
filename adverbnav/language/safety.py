"""Safety rules every plan passes, whichever parser made it (rules or LLM).

1. Every number said with a speed unit must be a speed the robot can drive: a negative
   number, NaN, infinity, zero, something that is not a number ("3.5.2") or a speed above the
   robot's maximum (``SpeedConfig.max_speed``, default 4.0 m/s) is an error naming the number.
2. No leg may be faster than the robot's maximum.
3. The plan never prefers a terrain the instruction says to avoid: such a terrain is moved
   to the leg's avoid list and a warning says so.
4. A negated speed word never gives that speed: "don't go fast" caps the legs it set at the
   slow tier ("don't go too fast": moderate).
5. A landmark is a noun phrase naming a physical thing, not a verb, adverb, number or unit;
   a leg whose landmark is not one could never end, so the plan is refused with a sentence
   naming the phrase.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable

from adverbnav.errors import InstructionError
from adverbnav.language.adverbs import UNIT_FACTORS, SpeedConfig, SpeedLexicon
from adverbnav.language.reading import prepare
from adverbnav.plan import Leg, Plan

__all__ = ["check_plan", "check_speeds_said", "is_landmark_phrase", "said_to_avoid"]


def _word_set(text: str) -> frozenset[str]:
    return frozenset(text.split())


_UNIT_RE = "|".join(
    re.escape(u).replace(r"\ ", r"\s*") for u in sorted(UNIT_FACTORS, key=len, reverse=True)
)
_NUMBERISH = re.compile(
    r"(?<![\w.])(?P<num>(?:(?:minus|negative)\s+[a-z\s-]+?|[-+]\s*)?"
    r"(?:nan|inf(?:inity)?|\d[\d.,]*(?:e[-+]?\d+)?(?:\s*/\s*\d+)?|\.\d+))"
    rf"\s*(?P<unit>{_UNIT_RE})(?![\w])",
    re.IGNORECASE,
)
_NEGATIVE_WORDS = re.compile(
    rf"(?<![\w])(?:minus|negative)\s+(?:[a-z]+[\s-]+){{0,5}}?(?:{_UNIT_RE})(?![\w])", re.IGNORECASE
)
_NOT_THINGS = _word_set(
    """
    minus negative
    half quarter passing nearby somewhere anywhere everywhere there here it them this that
    speed pace rate slowly quickly fast slow quick left right straight ahead forward back
    way end start while bit moment time minute second seconds minutes meters metres m km mph
    kph going driving moving turning passing seeing reaching getting something anything
    """
)


def _value(raw: str) -> float | None:
    """The number in ``raw`` ('3,5' and '10,000' read as people mean them), or None."""
    text = raw.strip().lower().replace(" ", "")
    if "/" in text:
        num, _, den = text.partition("/")
        try:
            return float(num) / float(den) if float(den) else None
        except ValueError:
            return None
    if re.fullmatch(r"\d{1,3}(?:,\d{3})+", text) and not text.startswith("0"):
        text = text.replace(",", "")
    elif text.count(",") == 1 and "." not in text:
        text = text.replace(",", ".")
    try:
        return float(text)
    except ValueError:
        return None


def check_speeds_said(text: str, config: SpeedConfig | None = None) -> None:
    """Raise InstructionError naming the first number said with a unit that is no drivable speed."""
    config = config or SpeedConfig()
    prepared = prepare(text)
    negative = _NEGATIVE_WORDS.search(prepared)
    if negative:
        raise InstructionError(
            f"The speed '{' '.join(negative.group(0).split())}' is negative; give a speed above 0, "
            "e.g. '1.5 m/s'."
        )
    for match in _NUMBERISH.finditer(prepared):
        said = " ".join(match.group(0).split())
        raw = match.group("num").strip()
        unit = " ".join(match.group("unit").lower().split())
        factor = UNIT_FACTORS.get(unit) or UNIT_FACTORS.get(unit.replace(" ", ""))
        if re.match(r"(?:minus|negative|-)", raw, re.IGNORECASE):
            raise InstructionError(
                f"The speed '{said}' is negative; give a speed above 0, e.g. '1.5 m/s'."
            )
        raw = raw.lstrip("+").strip()
        value = _value(raw)
        if value is None or not math.isfinite(value) or factor is None:
            raise InstructionError(
                f"'{said}' cannot be read as a speed; give a number such as '1.5 m/s'."
            )
        speed = value * factor
        if speed <= 0:
            raise InstructionError(
                f"The speed '{said}' is not above 0; give a speed the robot can drive."
            )
        if speed > config.max_speed + 1e-9:
            raise InstructionError(
                f"The speed '{said}' ({speed:.3g} m/s) is above the robot's maximum of "
                f"{config.max_speed:g} m/s; give a lower speed."
            )


def is_landmark_phrase(phrase: str) -> bool:
    """Whether a phrase can name a thing to see: a noun head, no bare number, unit or adverb."""
    words = phrase.split()
    if not words or any(w.replace(".", "").isdigit() for w in words):
        return False
    head = words[-1]
    if head in _NOT_THINGS or len(head) < 3 or not head.isalpha():
        return False
    if head.endswith("ly") and not head.endswith(("ply", "lly", "bly")) and len(head) > 5:
        return False
    return sum(len(w) == 1 for w in words) < 2


_AVOID_CUE = re.compile(
    r"\b(?:avoid|avoiding|shun|bypass|skirt|don't|do not|dont|never|not|no|stay off|keep off|"
    r"get off|steer clear of|keep clear of|stay clear of|clear of|away from|instead of|rather than|"
    r"berth|without)\b"
)
_SCOPE_BREAK = re.compile(
    r"\b(?:but|instead|rather|then|use|take|follow|stick|prefer|keep to|stay on|choose|drive on|"
    r"go on|while|whilst|when|until|till|after|once|if|and\s+(?:then\s+)?(?:go|drive|travel|"
    r"head|move|ride|roll|continue|carry|keep|stay|take|use|follow|stick|walk|run|trot))\b"
)


def said_to_avoid(text: str, terrain: str, lexicon: SpeedLexicon) -> bool:
    """Whether ``terrain`` lies in the scope of an avoid word or negation of ``text``.

    The scope runs from the cue to the end of its clause (comma, 'but', 'then', 'use' ...);
    a speed phrase inside it takes the negation ("don't go fast on the gravel road").
    """
    lowered = " ".join(prepare(text).casefold().replace("’", "'").split())
    for match in re.finditer(rf"(?<![\w']){re.escape(terrain)}(?![\w'])", lowered):
        clause = re.split(r"[,.;:!?]", lowered[: match.start()])[-1]
        cues = list(_AVOID_CUE.finditer(clause))
        if not cues:
            continue
        scope = clause[cues[-1].end() :]
        scope = re.sub(
            r"^\s*(?:ever\s+)?(?:take|use|follow|choose|prefer|go|drive|ride)\b", "", scope
        )
        if _SCOPE_BREAK.search(scope) or lexicon.find(cues[-1].group(0) + scope):
            continue
        return True
    return False


def _avoid_fix(leg: Leg, avoided: Iterable[str], warnings: list[str]) -> Leg:
    bad = [t for t in leg.terrain if t in avoided]
    if not bad:
        return leg
    for t in bad:
        message = f"moved '{t}' from the preferred to the avoided terrains: the instruction says to avoid it"
        if message not in warnings:
            warnings.append(message)
    terrain = [t for t in leg.terrain if t not in bad]
    avoid = list(dict.fromkeys([*leg.avoid, *bad]))
    return leg.model_copy(update={"terrain": terrain, "avoid": avoid})


def check_plan(
    plan: Plan,
    text: str,
    config: SpeedConfig | None = None,
    avoided: Iterable[str] = (),
    notes: Iterable[str] = (),
    lexicon: SpeedLexicon | None = None,
) -> Plan:
    """``plan`` made safe for ``text``, with warnings; raises InstructionError when it cannot be.

    ``avoided`` are the terrains the instruction says to stay off (as read by the rules
    parser); ``notes`` are what the parser assumed, kept as the plan's first warnings;
    ``lexicon`` saves building one for ``config`` on every call.
    """
    config = config or SpeedConfig()
    check_speeds_said(text, config)
    lexicon = lexicon or SpeedLexicon(config)
    lowered = " ".join(prepare(text).casefold().split())
    negated = [
        m
        for m in lexicon.find_all(lowered)
        if m.adverb
        and re.match(r"(?:don't|do not|dont|never|no|there's no|you don't|in no)\b", m.adverb)
    ]
    avoided = set(avoided) | {
        t for leg in plan.legs for t in leg.terrain if said_to_avoid(text, t, lexicon)
    }
    warnings = list(dict.fromkeys([*plan.warnings, *notes]))
    legs: list[Leg] = []
    for leg in plan.legs:
        if leg.speed > config.max_speed + 1e-9:
            raise InstructionError(
                f"The plan asks for {leg.speed:g} m/s, above the robot's maximum of "
                f"{config.max_speed:g} m/s; give a lower speed."
            )
        for mention in negated:
            words = set(mention.adverb.split())
            from_negated = leg.adverb is not None and set(leg.adverb.split()) <= words
            if from_negated and leg.speed > mention.speed + 1e-9:
                warnings.append(
                    f"'{mention.adverb}' is a negation: capped the leg at {mention.speed:g} m/s"
                )
                leg = leg.model_copy(update={"speed": mention.speed, "adverb": mention.adverb})
        if leg.until is not None and not is_landmark_phrase(leg.until):
            raise InstructionError(
                f"'{leg.until}' was taken as a landmark but is not something the robot can see, "
                "so that leg could never end; name a thing to look for, e.g. 'until the red barn'."
            )
        legs.append(_avoid_fix(leg, avoided, warnings))
    return Plan(legs=legs, warnings=warnings)
