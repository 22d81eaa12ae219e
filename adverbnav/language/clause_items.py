"""What one stretch of instruction text says, apart from landmark triggers: speeds, a turn,
the terrains to avoid ("avoid X", "stay off X", "don't drive on X") and the preferred ones ("on
X", "take X", "follow X", alternatives joined by 'or' / 'otherwise').

The rules parser (``rules.py``) splits an instruction into clauses and finds the triggers; this
reader turns the text around them into :class:`Items`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from adverbnav.language.adverbs import SpeedLexicon
from adverbnav.language.cues import (
    ALTERNATIVE,
    AVOID,
    CONDITIONAL,
    CONTINUE,
    HAZARD_HEADS,
    MASK,
    NEG_NO,
    NEG_VERB,
    NOT_TERRAIN_OBJECTS,
    PLACE_HEADS,
    POSITION_WORDS,
    PRONOUNS,
    TERRAIN_CUE,
    TERRAIN_HEADS,
    TURN,
    TURN_ADJECTIVE,
    VERBS,
    noun_phrase,
    valid_phrase,
)

__all__ = ["Items", "ItemReader"]


@dataclass
class Items:
    """What one stretch of clause text says."""

    terrain: list[str] = field(default_factory=list)
    avoid: list[str] = field(default_factory=list)
    speeds: list[tuple[float, str | None]] = field(default_factory=list)
    continues: bool = False
    stop: bool = False
    turn: str | None = None

    def actionable(self) -> bool:
        return bool(self.terrain or self.avoid or self.speeds or self.continues or self.turn)


class ItemReader:
    """Reads :class:`Items` from clause text with one robot's speed lexicon."""

    def __init__(self, lexicon: SpeedLexicon) -> None:
        self.lexicon = lexicon

    def is_terrain_phrase(self, phrase: str) -> bool:
        """Whether a phrase names a surface to drive on (not a place like 'fork' or 'bridge')."""
        words = phrase.split()
        if "in" in words[1:]:  # "fork in road": the head is before the "in"
            words = words[: words.index("in", 1)]
        return bool(words) and words[-1] in TERRAIN_HEADS and words[-1] not in PLACE_HEADS

    def mask_speeds(self, text: str) -> str:
        """``text`` with every speed mention blanked out (same length)."""
        chars = list(text)
        for mention in self.lexicon.find_all(text):
            for i in range(mention.start, mention.end):
                chars[i] = MASK
        return "".join(chars)

    def items(
        self, text: str, current: float | None = None, landmark_clause: bool = False
    ) -> Items:
        """Speeds, avoided and preferred terrains said in a stretch of text (no triggers).

        ``current`` is the speed in force before this text, for relative words ('faster');
        ``landmark_clause``: the clause names a landmark, so 'the left road' is a turn.
        """
        items = Items()
        if not text.strip():
            return items
        for mention in self.lexicon.find_all(text, current):
            items.speeds.append((mention.speed, mention.adverb))
        masked = self.mask_speeds(text)
        masked = self._take_turn(masked, items, landmark_clause)
        masked = CONDITIONAL.sub(MASK, masked)
        masked = self._take_avoid(masked, items)
        self._take_terrain(masked, items)
        if CONTINUE.search(masked):
            items.continues = True
        if re.search(r"\b(?:stop|halt|park)\b", masked):
            items.stop = True
        return items

    def _take_turn(self, masked: str, items: Items, landmark_clause: bool) -> str:
        """'take a left', 'keep right', and 'the left road' when the clause names a landmark."""
        match = TURN.search(masked)
        if match is not None:
            items.turn = match.group("a") or match.group("b")
            return masked[: match.start()] + MASK * len(match.group(0)) + masked[match.end() :]
        match = TURN_ADJECTIVE.search(masked)
        if match is not None and landmark_clause:
            items.turn = match.group("c")
            return (
                masked[: match.start()]
                + "the"
                + " " * (len(match.group(0)) - 3)
                + masked[match.end() :]
            )
        return masked

    def phrase_list(self, text: str) -> tuple[list[str], int]:
        """Noun phrases joined by 'and' / 'or' / ',' at the start of text, and chars used."""
        phrases: list[str] = []
        pos = 0
        while True:
            phrase, used = noun_phrase(text[pos:])
            if not valid_phrase(phrase):
                break
            phrases.append(phrase)
            pos += used
            joiner = re.match(
                r"\s*(?:,\s*)?(?:or|and|nor|as\s+well\s+as|plus|,)\s+(?:also\s+)?(?:the\s+|any\s+)?(?!"
                + "|".join(sorted(VERBS))
                + r"\b)",
                text[pos:],
            )
            if not joiner:
                break
            pos += joiner.end()
        return phrases, pos

    def _take_avoid(self, masked: str, items: Items) -> str:
        for pattern in (NEG_VERB, NEG_NO, AVOID):
            while True:
                match = pattern.search(masked)
                if match is None:
                    break
                phrases, used = self.phrase_list(masked[match.end() :])
                phrases = [p for p in phrases if p not in PRONOUNS]
                end = match.end() + used
                masked = masked[: match.start()] + MASK * (end - match.start()) + masked[end:]
                for phrase in phrases:
                    if phrase not in items.avoid:
                        items.avoid.append(phrase)
        return masked

    def _take_terrain(self, masked: str, items: Items) -> None:
        found = False
        for match in TERRAIN_CUE.finditer(masked):
            phrase, used = noun_phrase(masked[match.end() :])
            if not valid_phrase(phrase) or not self._plausible_terrain(match.group(0), phrase):
                continue
            found = True
            self._add_terrain(items, phrase)
            rest = masked[match.end() + used :]
            while True:
                alternative = ALTERNATIVE.match(rest)
                if alternative is None:
                    break
                phrase2, used2 = noun_phrase(rest[alternative.end() :])
                if not valid_phrase(phrase2):
                    break
                self._add_terrain(items, phrase2)
                rest = rest[alternative.end() + used2 :]
        if not found:
            for match in re.finditer(r"(?:^|(?<=\s))[\w']+", masked):
                phrase, _ = noun_phrase(masked[match.start() :])
                if (
                    valid_phrase(phrase)
                    and self.is_terrain_phrase(phrase)
                    and phrase.split()[-1] not in HAZARD_HEADS
                ):
                    self._add_terrain(items, phrase)
                    break

    def _plausible_terrain(self, cue: str, phrase: str) -> bool:
        """Reject cue + object pairs that are not a surface ('take a break', 'in front')."""
        cue = " ".join(cue.split())
        words = phrase.split()
        if words[-1] in NOT_TERRAIN_OBJECTS:
            return False
        if cue in ("in", "up", "down", "enter", "entering", "join", "joining"):
            return words[-1] in TERRAIN_HEADS
        return words[-1] not in POSITION_WORDS

    def _add_terrain(self, items: Items, phrase: str) -> None:
        if phrase not in items.terrain and phrase not in items.avoid:
            items.terrain.append(phrase)
