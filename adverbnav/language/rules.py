"""The embedded instruction parser: deterministic text -> Plan, offline, no model.

How an instruction is read:
1. Normalise (Unicode NFKC, lower case, fillers dropped) and split into sentences and clauses
   (commas, 'then', 'but', and 'and' when a new verb follows it).
2. In each clause, mark the speed mentions (``SpeedLexicon``), the avoid phrases ("avoid X",
   "stay off X", "don't drive on X", ...), the landmark trigger and the preferred terrains
   ("on X", "take X", "follow X", alternatives joined by 'or' / 'otherwise').
3. A landmark trigger ends the current leg:
   - "until (you see / reach / get to) X", "as far as X": the clause's own words belong to the
     leg that ends at X;
   - "when / once / as soon as you see / pass / reach X", "after X", "at X": said first
     ("When you pass X, slow down") the rest starts the next leg; said last ("slow down when
     you see X") the clause's words belong to the next leg;
   - "stop at X", "stop when you reach X", "until X, and stop": X ends the last leg.
   Descriptive mentions ("past the old well") are not triggers.
4. Unsaid attributes (terrain, avoid, speed) carry over from the previous leg; a plan whose
   first leg names no speed gets the cruise speed.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from pydantic import ValidationError

from adverbnav.errors import InstructionError
from adverbnav.language.adverbs import SpeedConfig, SpeedLexicon
from adverbnav.language.clause_items import ItemReader, Items
from adverbnav.language.cues import (
    ALTERNATIVE,
    GOAL,
    NP_STOP,
    PARTICIPLE,
    SPLIT_CLAUSES,
    SPLIT_SENTENCES,
    STOP_AT,
    TERRAIN_HEADS,
    TRIGGERS,
    VERBS,
    normalize,
    noun_phrase,
    valid_phrase,
)
from adverbnav.language.reading import read
from adverbnav.language.safety import check_plan, check_speeds_said
from adverbnav.plan import MAX_SPEED_MPS, Leg, Plan

__all__ = ["MAX_INSTRUCTION_CHARS", "RulesParser"]

MAX_INSTRUCTION_CHARS = 5000


@dataclass
class _Draft:
    """A leg being assembled: None / empty means 'not said' (carried over later)."""

    terrain: list[str] = field(default_factory=list)
    avoid: list[str] = field(default_factory=list)
    speed: float | None = None
    adverb: str | None = None
    until: str | None = None
    turn: str | None = None
    content: bool = False

    def has_content(self) -> bool:
        return bool(
            self.content
            or self.terrain
            or self.avoid
            or self.speed is not None
            or self.until
            or self.turn
        )


class RulesParser:
    """Deterministic instruction parser; ``parse(text) -> Plan`` or ``InstructionError``."""

    def __init__(self, speed_config: SpeedConfig | None = None) -> None:
        self.lexicon = SpeedLexicon(speed_config)
        self.config = self.lexicon.config
        self._reader = ItemReader(self.lexicon)

    # ---------------------------------------------------------------------------------------
    def parse(self, text: str) -> Plan:
        """Turn one instruction into a Plan; raises InstructionError if nothing is actionable."""
        self._last_target: int | None = None
        if not isinstance(text, str):
            raise InstructionError("The instruction must be text; give it as a string.")
        if len(text) > MAX_INSTRUCTION_CHARS:
            raise InstructionError(
                f"The instruction is {len(text)} characters long; give at most "
                f"{MAX_INSTRUCTION_CHARS} characters (a few sentences)."
            )
        if not re.search(r"\w", normalize(text)):
            raise InstructionError(
                "The instruction is empty; say where and how to drive, e.g. 'go slowly on the dirt road'."
            )
        check_speeds_said(text, self.config)
        reading = read(text, self._is_known, self._speed_span)
        norm = normalize(reading.text)
        drafts = [_Draft()]
        self._last_kind: str | None = None
        for sentence in SPLIT_SENTENCES.split(norm):
            for clause in self._clauses(sentence):
                self._read_clause(clause, drafts)
        plan = self._finish(drafts, text)
        avoided = {a for d in drafts for a in d.avoid}
        notes = [*reading.notes, *self._terrain_notes(plan)]
        return check_plan(
            plan, text, self.config, avoided=avoided, notes=notes, lexicon=self.lexicon
        )

    def _is_known(self, word: str) -> bool:
        """A word of the instruction vocabulary (so not the robot's name)."""
        return word in TERRAIN_HEADS or word in NP_STOP or self.lexicon.find(word) is not None

    def _speed_span(self, text: str) -> tuple[int, int] | None:
        mention = self.lexicon.find(text)
        return None if mention is None else (mention.start, mention.end)

    def _terrain_notes(self, plan: Plan) -> list[str]:
        """A warning for each preferred terrain whose head is no known surface word."""
        notes = []
        for leg in plan.legs:
            for phrase in leg.terrain:
                if phrase.split()[-1] not in TERRAIN_HEADS:
                    notes.append(f"took '{phrase}' as a terrain")
        return list(dict.fromkeys(notes))

    # ---------------------------------------------------------------------------------------
    def _clauses(self, sentence: str) -> list[str]:
        """Split a sentence at commas / 'then' / 'but', and at 'and' followed by a verb."""
        pieces = [p for p in SPLIT_CLAUSES.split(sentence) if p and p.strip()]
        merged: list[str] = []
        for piece in pieces:
            piece = piece.strip()
            if merged and (
                ALTERNATIVE.match(piece)
                and re.match(r"(?:or|otherwise|else|failing|if|alternatively)\b", piece)
            ):
                merged[-1] = merged[-1] + " , " + piece
                continue
            merged.append(piece)
        out: list[str] = []
        for piece in merged:
            parts = re.split(r"\s+and\s+(?=(?:" + "|".join(sorted(VERBS)) + r")\b)", piece)
            out.extend(p for p in parts if p.strip())
        return out

    def _read_clause(self, clause: str, drafts: list[_Draft]) -> None:
        """Apply one clause to the drafts, splitting legs at its landmark trigger."""
        self._clause_landmark = self._find_trigger(clause) is not None
        if self._last_kind in ("via", "past") and self._landmark_list(clause, drafts):
            return
        if PARTICIPLE.match(clause) and self._last_target is not None:
            # "..., staying on the gravel road": a modifier of the clause before
            self._apply(drafts[self._last_target], self._items_at(drafts, clause))
            return
        for _ in range(8):
            trigger = self._find_trigger(clause)
            if trigger is None:
                self._apply(drafts[-1], self._items_at(drafts, clause))
                self._last_target = len(drafts) - 1
                return
            kind, start, landmark, end = trigger
            self._last_kind = kind
            if kind in ("via", "past"):
                more, used = self._more_landmarks(clause[end:])
                end += used
                for extra in [landmark, *more][:-1]:
                    self._close(drafts, extra)
                landmark = [landmark, *more][-1]
                if more:
                    self._last_target = len(drafts) - 1
                kind = "until"
            before, after = clause[:start], clause[end:]
            before_items = self._items_at(drafts, before)
            if kind in ("until", "stop", "goal"):
                # "drive on X until Y at a moderate speed": all of it ends at Y
                target = len(drafts) - 1
                self._apply(drafts[target], before_items)
                after_trigger = self._find_trigger(after)
                tail = after if after_trigger is None else after[: after_trigger[1]]
                self._apply(drafts[target], self._items_at(drafts, tail))
                after = after[len(tail) :]
                self._close(drafts, landmark)
                self._last_target = target
            elif before_items.actionable() and self._tail_actionable(drafts, after):
                # "drive on A when you pass X slow down" (no commas): A before X, the rest after
                self._apply(drafts[-1], before_items)
                self._close(drafts, landmark)
                self._last_target = len(drafts) - 1
            elif before_items.actionable():
                # "slow down when you see X": the words take effect at X
                self._close(drafts, landmark)
                self._apply(drafts[-1], before_items)
                self._last_target = len(drafts) - 1
            else:
                self._close(drafts, landmark)
                self._last_target = len(drafts) - 1
            clause = after
            if not clause.strip():
                return

    def _more_landmarks(self, rest: str) -> tuple[list[str], int]:
        """Landmarks joined to a first one: '... past X, Y and Z' -> [Y, Z] and chars used."""
        found: list[str] = []
        pos = 0
        while True:
            joiner = re.match(r"\s*(?:,\s*)?(?:and|,)\s+(?:then\s+)?(?:also\s+)?", rest[pos:])
            if not joiner or re.match(
                r"(?:" + "|".join(sorted(VERBS)) + r")\b", rest[pos + joiner.end() :]
            ):
                return found, pos
            phrase, used = noun_phrase(self._reader.mask_speeds(rest[pos + joiner.end() :]))
            if not valid_phrase(phrase) or self._reader.is_terrain_phrase(phrase):
                return found, pos
            found.append(phrase)
            pos += joiner.end() + used

    def _landmark_list(self, clause: str, drafts: list[_Draft]) -> bool:
        """A clause of bare noun phrases after a landmark route ('..., the statue, the kiosk')."""
        phrases, used = self._reader.phrase_list(clause)
        if (
            not phrases
            or clause[used:].strip(" ,.")
            or any(self._reader.is_terrain_phrase(p) or self.lexicon.find(p) for p in phrases)
        ):
            return False
        for phrase in phrases:
            self._close(drafts, phrase)
        self._last_target = len(drafts) - 1
        return True

    def _tail_actionable(self, drafts: list[_Draft], after: str) -> bool:
        """Whether the words after a landmark, up to the next trigger, say something to do."""
        following = self._find_trigger(after)
        tail = after if following is None else after[: following[1]]
        return self._items_at(drafts, tail).actionable()

    def _items_at(self, drafts: list[_Draft], text: str) -> Items:
        speeds = [d.speed for d in drafts if d.speed is not None]
        return self._items(text, speeds[-1] if speeds else None)

    def _close(self, drafts: list[_Draft], landmark: str) -> None:
        """End the current leg at ``landmark`` and open the next one."""
        current = drafts[-1]
        if not current.has_content() and len(drafts) > 1 and drafts[-2].until == landmark:
            return  # "... until the car. After the car, ...": the same sighting again
        if current.until is not None:
            drafts.append(_Draft())
            current = drafts[-1]
        current.until = landmark
        drafts.append(_Draft())

    def _apply(self, draft: _Draft, items: Items) -> None:
        for phrase in items.terrain:
            if phrase not in draft.terrain:
                draft.terrain.append(phrase)
        for phrase in items.avoid:
            if phrase not in draft.avoid:
                draft.avoid.append(phrase)
        if items.speeds and draft.speed is None:
            numeric = [sp for sp in items.speeds if sp[1] is None]
            draft.speed, draft.adverb = numeric[0] if numeric else items.speeds[0]
        draft.content = draft.content or items.continues
        if items.turn and draft.turn is None:
            draft.turn = items.turn

    # ---------------------------------------------------------------------------------------
    def _find_trigger(self, clause: str) -> tuple[str, int, str, int] | None:
        """(kind, start, landmark, end) of the first landmark trigger in the clause, or None."""
        masked = self._reader.mask_speeds(clause)
        best: tuple[str, int, str, int] | None = None
        candidates: list[tuple[str, re.Match[str]]] = []
        for match in STOP_AT.finditer(masked):
            candidates.append(("stop", match))
        for match in GOAL.finditer(masked):
            candidates.append(("goal", match))
        for kind, pattern in TRIGGERS:
            for match in pattern.finditer(masked):
                candidates.append((kind, match))
        for kind, match in sorted(candidates, key=lambda c: (c[1].start(), -len(c[1].group(0)))):
            if best is not None and match.start() >= best[1]:
                break
            landmark, used = noun_phrase(masked[match.end() :])
            if not valid_phrase(landmark):
                continue
            if (
                kind in ("at", "to", "until")
                and self._reader.is_terrain_phrase(landmark)
                and kind != "until"
            ):
                continue
            if (
                kind == "when"
                and masked[match.start() :].startswith("on ")
                and not re.match(
                    r"on\s+(?:reaching|seeing|passing|getting|arriving|coming|spotting)",
                    masked[match.start() :],
                )
            ):
                continue
            if (
                kind == "when"
                and re.match(r"as\s+", masked[match.start() :])
                and not re.match(r"as\s+(?:you|we|soon)", masked[match.start() :])
            ):
                continue
            if kind == "past" and self._items(masked[: match.start()]).terrain:
                continue  # "drive past the old well on the dirt road": description, not a leg
            if kind == "past" and self._items(masked[match.end() + used :]).terrain:
                continue
            if kind == "to_after":
                before_word = re.findall(r"[\w']+", masked[: match.start()])[-1:]
                if not before_word or before_word[0] not in TERRAIN_HEADS:
                    continue  # "the gravel road to the tower", not "switch to" or "want to"
                kind = "to"
            if kind == "to":
                kind = "until"
            best = (kind, match.start(), landmark, match.end() + used)
        return best

    def _items(self, text: str, current: float | None = None) -> Items:
        return self._reader.items(text, current, getattr(self, "_clause_landmark", False))

    # ---------------------------------------------------------------------------------------
    def _finish(self, drafts: list[_Draft], original: str) -> Plan:
        while len(drafts) > 1 and not drafts[-1].has_content():
            drafts.pop()
        drafts = [d for i, d in enumerate(drafts) if d.has_content() or i == len(drafts) - 1]
        if not any(d.terrain or d.avoid or d.speed is not None or d.until for d in drafts):
            shown = " ".join(original.split())
            shown = shown if len(shown) <= 60 else shown[:57] + "..."
            raise InstructionError(
                f"The instruction '{shown}' names no terrain, speed or landmark; say for example "
                "'drive slowly on the dirt road until you see the red barn'."
            )
        legs: list[Leg] = []
        terrain: list[str] = []
        avoid: list[str] = []
        speed = self.config.cruise
        for draft in drafts:
            adverb = None
            if draft.speed is not None:
                speed, adverb = draft.speed, draft.adverb
            if draft.terrain:
                terrain = list(draft.terrain)
                avoid = [a for a in avoid if a not in terrain]
            if draft.avoid:
                avoid = (
                    list(dict.fromkeys(avoid + draft.avoid))
                    if not draft.terrain
                    else list(draft.avoid)
                )
                terrain = [t for t in terrain if t not in avoid]
            if speed > MAX_SPEED_MPS or speed <= 0:
                raise InstructionError(
                    f"The speed {speed:g} m/s in the instruction is outside 0-{MAX_SPEED_MPS:g} m/s; "
                    "give a speed the robot can drive."
                )
            try:
                legs.append(
                    Leg(
                        terrain=terrain,
                        avoid=avoid,
                        speed=speed,
                        adverb=adverb,
                        until=draft.until,
                        turn=draft.turn,
                    )
                )
            except ValidationError as exc:
                raise InstructionError(
                    f"The instruction gives a leg that cannot be driven ({exc.errors()[0]['msg']}); rephrase it."
                ) from None
        return Plan(legs=legs)
