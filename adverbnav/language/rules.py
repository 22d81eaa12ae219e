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
import unicodedata
from dataclasses import dataclass, field

from pydantic import ValidationError

from adverbnav.errors import InstructionError
from adverbnav.language.adverbs import SpeedConfig, SpeedLexicon
from adverbnav.plan import MAX_SPEED_MPS, Leg, Plan, normalize_phrase

__all__ = ["MAX_INSTRUCTION_CHARS", "RulesParser"]

MAX_INSTRUCTION_CHARS = 5000
_MASK = "\x00"


def _word_set(text: str) -> frozenset[str]:
    """A set of words written as one whitespace-separated block."""
    return frozenset(text.split())


_FILLERS = re.compile(
    r"\b(?:please|kindly|okay|ok|alright|all right|um+|uh+|er|hey robot|hey|robot|"
    r"i want you to|i'd like you to|i would like you to|could you|can you|would you|"
    r"you should|you must|you need to|make sure to|make sure you|try to|be sure to|"
    r"go ahead and|i need you to|let's|lets)\b"
)

_VERBS = _word_set(
    """
    go drive take keep stay stop turn head continue proceed move follow use switch slow
    speed avoid reach make get ride travel cruise roll navigate steer change merge join
    enter cross watch look be try do don't dont never carry hold maintain remain resume
    accelerate decelerate brake park halt wait come hurry rush crawl inch pick prefer choose
    stick start begin set leave exit return pull finish end bear veer swing ease reduce
    increase lower raise push run walk let when once until till after then also finally
    afterwards next
    """
)
_NP_STOP = (
    _word_set(
        """
    and or then but until till when once after before at on onto to toward towards with for
    by near past from into in over under beside behind across along through via if unless so
    because while as where which that who is are was were it you we ahead there here now
    again instead first next too also whenever otherwise else without keeping staying
    avoiding going driving heading making taking following around up down off out away
    between within against like than either neither nor not no all way whichever wherever i
    me my this these those its do don't dont can could will would should must may might has
    have had be been being left right straight forward forwards back slightly always still
    just only even mostly mainly preferably possible possibly ideally please anymore any
    about whilst except beyond amid among comes appears shows becomes emerges looms pops
    gets turns starts begins ends nice
    """
    )
    | _VERBS
)
_ADJECTIVE_STOPS = {"left", "right", "first", "next", "last", "straight", "back", "up", "down"}
_TRAILING_NOUNS = {"stop", "park", "turn", "crossing", "end", "start", "pass"}
_NOT_TERRAIN_OBJECTS = _word_set(
    """
    break care turn left right look photo picture rest moment second minute chance breath
    step easy note time lead wheel shortcut route way instructions advice signs sign rules
    """
)
_CORE_STOP = _word_set(
    """
    when once until till after then also finally afterwards next be do don't dont never let
    avoid slow speed try
    """
)
_DETERMINERS = {
    "the",
    "a",
    "an",
    "your",
    "our",
    "that",
    "this",
    "some",
    "those",
    "these",
    "its",
    "their",
}
_PRONOUNS = {"it", "them", "this", "that", "there", "here", "me", "us", "one", "him", "her"}
_NOT_LANDMARK_HEADS = _word_set(
    """
    while bit moment second seconds minute minutes time times end start beginning least most
    first last once all speed pace rate velocity same point meters metres meter metre feet
    yards miles kilometers kilometres m km way left right
    """
)
_PLACE_HEADS = _word_set(
    """
    fork junction intersection bend corner crossing bridge edge cliff drop hill mountain pass
    river lake pond creek stream ditch curb kerb puddle lot parking
    """
)
"""Heads that _TERRAIN_HEADS shares with places a landmark clause may name."""
_HAZARD_HEADS = _word_set(
    """
    water river stream creek pond lake swamp marsh bog hill slope edge drop ditch embankment bank
    """
)
"""Heads never taken as a preferred terrain without an explicit cue ('on', 'take')."""
_POSITION_WORDS = _word_set("side top foot own course front middle")
_TERRAIN_HEADS = _word_set(
    """
    road roads path paths track tracks trail trails street streets lane lanes shoulder grass
    grassland field fields meadow lawn turf gravel dirt sand sands mud asphalt tarmac
    concrete pavement highway route driveway sidewalk surface ground terrain strip verge
    beach snow ice rocks pebbles cobblestones cobbles bricks bridge ramp avenue boulevard
    alley dune dunes soil clay moss brush scrub forest woods lawns prairie pasture grasses
    weeds gravels pathway walkway footpath byway motorway freeway roadway carriageway lot
    parking tarmacadam macadam blacktop paving pavers flagstones stones dust earth puddle
    puddles water river stream creek pond lake swamp marsh bog hill slope cliff edge drop
    ditch embankment bank curb kerb median crossing fork junction intersection bend corner
    mountain pass
    """
)
_LANDMARK_VERBS = (
    r"(?:you\s+|we\s+|it\s+|the\s+robot\s+|the\s+car\s+)?(?:can\s+|could\s+|will\s+|'ll\s+)?"
    r"(?:have\s+|'ve\s+|ve\s+|are\s+|'re\s+|re\s+|get\s+|got\s+|have\s+got\s+|is\s+|'s\s+)?"
    r"(?:past|beyond|see|sees|seen|spot|spots|spotted|reach|reaches|reached|reaching|pass|passes|passed|passing|"
    r"get\s+to|gets\s+to|got\s+to|getting\s+to|come\s+to|comes\s+to|coming\s+to|arrive\s+at|"
    r"arrives\s+at|arrived\s+at|arriving\s+at|hit|hits|encounter|encounters|encountered|meet|"
    r"find|notice|notices|noticed|approach|approaches|approaching|come\s+across|make\s+it\s+to|"
    r"go\s+past|drive\s+past|gone\s+past|driven\s+past|get\s+past|got\s+past|cross|crossed|"
    r"level\s+with|next\s+to|beside|near|close\s+to|at|by|seeing|spotting|sighting|sight)\s+"
)
_UNTIL_VERBS = (
    r"(?:you\s+|we\s+|it\s+)?(?:can\s+|could\s+)?(?:have\s+|'ve\s+|are\s+|'re\s+|get\s+)?"
    r"(?:see|spot|reach|reaching|get\s+to|come\s+to|arrive\s+at|pass|passed|passing|hit|"
    r"encounter|approach|find|make\s+it\s+to|go\s+past|are\s+at|at|near|next\s+to|close\s+to|"
    r"seeing|spotting|getting\s+to|arriving\s+at|coming\s+to|come\s+across|level\s+with|beside|"
    r"in\s+front\s+of|notice|sight)\s+"
)
_TRIGGERS = [
    ("until", re.compile(rf"\b(?:up\s+)?(?:until|till|til|'til)\s+(?:{_UNTIL_VERBS})?")),
    (
        "until",
        re.compile(r"\b(?:as\s+far\s+as|all\s+the\s+way\s+(?:to|up\s+to)|up\s+to)\s+(?:the\s+)?"),
    ),
    (
        "when",
        re.compile(
            rf"\b(?:when|once|as\s+soon\s+as|whenever|the\s+moment|right\s+after|just\s+after|soon\s+after|"
            rf"after|upon|on|by\s+the\s+time|the\s+instant|immediately\s+after|directly\s+after|"
            rf"as)\s+{_LANDMARK_VERBS}"
        ),
    ),
    (
        "when",
        re.compile(
            r"\b(?:right\s+|just\s+|immediately\s+|directly\s+|shortly\s+)?(?:after|past\s+the\s+point\s+of)\s+"
        ),
    ),
    ("when", re.compile(r"\b(?:once|when)\s+(?=(?:the|a|an)\s)")),
    ("at", re.compile(r"\b(?:right\s+|just\s+)?at\s+")),
    (
        "to",
        re.compile(
            r"\b(?:go|drive|head|continue|proceed|travel|ride|move|make\s+your\s+way|get|roll|cruise|"
            r"keep\s+going|keep\s+driving|carry\s+on|navigate|return|come|go\s+on|go\s+all\s+the\s+way)"
            r"\s+(?:\w+\s+){0,2}?(?:to|towards?|up\s+to)\s+"
        ),
    ),
]
_STOP_AT = re.compile(
    r"\b(?:stop|halt|park|come\s+to\s+a\s+(?:stop|halt)|pull\s+over|finish|end\s+up|end|wait)"
    r"(?:\s+(?:the\s+car|the\s+robot|driving|moving|completely|fully|right))?\s+"
    r"(?:at|by|near|next\s+to|beside|in\s+front\s+of|before|close\s+to|when|once|as\s+soon\s+as|"
    rf"after|upon|on\s+reaching|right\s+at|just\s+before|just\s+after)\s+(?:{_UNTIL_VERBS})?"
)
_GOAL = re.compile(
    r"\b(?:your\s+|the\s+|our\s+)?(?:goal|destination|target|finish|final\s+stop)\s+(?:is|will\s+be)\s+(?:at\s+)?"
)
_CONTINUE = re.compile(
    r"\b(?:continue|keep\s+going|keep\s+driving|keep\s+moving|carry\s+on|go\s+on|proceed|"
    r"move\s+on|press\s+on|push\s+on|resume|keep\s+on)\b"
)
_AVOID = re.compile(
    r"\b(?:avoid|avoiding|stay\s+(?:off|away\s+from|clear\s+of|out\s+of)|"
    r"staying\s+(?:off|away\s+from|clear\s+of|out\s+of)|keep\s+(?:off|away\s+from|clear\s+of|out\s+of)|"
    r"keeping\s+(?:off|away\s+from|clear\s+of|out\s+of)|steer\s+clear\s+of|steering\s+clear\s+of|"
    r"get\s+off|not\s+on|never\s+on|rather\s+than|instead\s+of|not|without\s+touching|"
    r"without\s+driving\s+on|without\s+going\s+on|away\s+from)\s+"
)
_NEG_VERB = re.compile(
    r"\b(?:don't|do\s+not|dont|never|don\s+t|not|no)\s+(?:ever\s+)?(?:drive|go|ride|get|step|enter|touch|"
    r"cross|use|head|move|wander|roll|turn|veer|stray|drive|travel|leave\s+\w+\s+for)\s*"
    r"(?:on(?:to)?|into|in|over|through|across|along|onto|off\s+onto)?\s+"
)
_NEG_NO = re.compile(r"\bno\s+(?:driving|going)\s+(?:on|onto|in|into|over|through)\s+")
_TERRAIN_CUE = re.compile(
    r"\b(?:on|onto|on\s+to|along|over|across|through|via|down|up|following|taking|using|"
    r"take|follow|use|choose|pick|prefer|preferring|keep\s+to|stick\s+to|stick\s+with|stay\s+on|"
    r"stay\s+in|keep\s+on|remain\s+on|drive\s+in|switch\s+to|switching\s+to|change\s+to|"
    r"move\s+to|move\s+onto|get\s+on|get\s+onto|turn\s+onto|turn\s+into|turn\s+on\s+to|"
    r"head\s+onto|head\s+for|join|joining|enter|entering|merge\s+onto|go\s+for|opt\s+for|"
    r"get\s+back\s+on|back\s+on|back\s+onto|return\s+to|go\s+back\s+to|stay\s+with|ride|"
    r"cross|crossing|traverse|in)\s+"
)
_ALTERNATIVE = re.compile(
    r"^\s*(?:,\s*)?(?:or\s+else|or\s+if\s+(?:it\s+is|it's|that\s+is|that's)\s+\w+\s*,?|or|and|otherwise|else|"
    r"failing\s+that|if\s+not|alternatively|and\s+otherwise|but\s+if\s+(?:it\s+is|it's|that\s+is|that's)\s+\w+\s*,?|"
    r"if\s+(?:it\s+is|it's|that\s+is|that's|the\s+road\s+is)\s+\w+\s*,?|"
    r"or\s+on|or\s+onto|or\s+take|or\s+use|or\s+the|or\s+along|else\s+on|otherwise\s+on|"
    r"otherwise\s+take|otherwise\s+use|and\s+on|and\s+onto|as\s+a\s+(?:backup|fallback)|"
    r"or\s+at\s+least|or\s+maybe)\s*,?\s*(?:take\s+|use\s+|on\s+|onto\s+|along\s+|the\s+)?"
)
_CONDITIONAL = re.compile(
    r"\b(?:if|when|where|whenever|wherever)\s+(?:it\s+is\s+|it's\s+|that's\s+|that\s+is\s+|the\s+\w+\s+is\s+|you\s+can\b|possible\b|"
    r"blocked\b|available\b|needed\b|necessary\b|there\s+is\s+one\b|it\s+exists\b)"
    r"(?:\s*(?:blocked|closed|impassable|available|possible|there|free|open|clear|not\s+\w+|"
    r"too\s+\w+|\w+ed))?"
)
_PARTICIPLE = re.compile(
    r"\s*(?:while\s+|and\s+)?(?:staying|keeping|sticking|remaining|avoiding|using|following|"
    r"driving|going|moving|travelling|traveling)\b"
)
_SPLIT_SENTENCES = re.compile(r"(?<!\d)[.!?;:]+(?!\d)|[.!?;:]+(?=\s|$)|\n+")
_SPLIT_CLAUSES = re.compile(
    r"\s*,\s*(?:and\s+then|and|then|but|so)?\s*|\s+(?:and\s+then|then|but\s+then|but|"
    r"after\s+that|afterwards|afterward|and\s+after\s+that|next|finally|and\s+finally|"
    r"and\s+later|later|thereafter)\s+"
)


@dataclass
class _Draft:
    """A leg being assembled: None / empty means 'not said' (carried over later)."""

    terrain: list[str] = field(default_factory=list)
    avoid: list[str] = field(default_factory=list)
    speed: float | None = None
    adverb: str | None = None
    until: str | None = None
    content: bool = False

    def has_content(self) -> bool:
        return bool(
            self.content or self.terrain or self.avoid or self.speed is not None or self.until
        )


@dataclass
class _Items:
    """What one stretch of clause text says."""

    terrain: list[str] = field(default_factory=list)
    avoid: list[str] = field(default_factory=list)
    speeds: list[tuple[float, str | None]] = field(default_factory=list)
    continues: bool = False
    stop: bool = False

    def actionable(self) -> bool:
        return bool(self.terrain or self.avoid or self.speeds or self.continues)


def _normalize(text: str) -> str:
    text = unicodedata.normalize("NFKC", text).casefold()
    text = text.replace("\u2019", "'").replace("\u2018", "'").replace("`", "'")
    text = re.sub(r"[\"“”«»()\[\]{}<>*_#~|\\^=+@$%&]", " ", text)
    text = re.sub(r"[^\w\s'/.,;:!?-]", " ", text)
    text = re.sub(r"(?<=\w)-(?=\w)", " ", text)
    text = re.sub(r"\s-+\s|^-+|-+$", " ", text)
    text = re.sub(r"\b(you|we|they)'re\b", r"\1 are", text)
    text = re.sub(r"\b(you|we|they|i)'ve\b", r"\1 have", text)
    text = re.sub(r"\b(you|we|they|i|it)'ll\b", r"\1 will", text)
    text = re.sub(r"\b(it|that|there)'s\b", r"\1 is", text)
    text = _FILLERS.sub(" ", text)
    return re.sub(r"[ \t\r\f\v]+", " ", text).strip()


def _noun_phrase(text: str, max_words: int = 6) -> tuple[str, int]:
    """The noun phrase at the start of ``text`` and the number of characters it used."""
    phrase: list[str] = []
    used = 0
    for match in re.finditer(r"\S+", text):
        raw = match.group(0)
        word = raw.strip(".,;:!?'")
        if _MASK in raw or not word:
            break
        if word in _DETERMINERS and not phrase:
            used = match.end()
            continue
        if word in _NP_STOP or word in _NOT_LANDMARK_HEADS and not phrase:
            nounlike = (word in _VERBS and word not in _CORE_STOP) or word in _ADJECTIVE_STOPS
            trailing = (
                bool(phrase) and word in _TRAILING_NOUNS and not _next_is_noun(text[match.end() :])
            )
            if not (nounlike and _next_is_noun(text[match.end() :])) and not trailing:
                break
        if word.isdigit() and not phrase:
            break
        phrase.append(word)
        used = match.end()
        if raw[-1] in ",;:!?" or len(phrase) >= max_words:
            break
    while phrase and phrase[-1] in {"of", "s", "'s"}:
        phrase.pop()
    text_phrase = normalize_phrase(" ".join(phrase))
    return text_phrase, used


def _next_is_noun(rest: str) -> bool:
    """True when the next word can continue a noun phrase ('stop' + 'sign')."""
    match = re.match(r"\s*([\w']+)", rest)
    if not match or _MASK in rest[: match.end()]:
        return False
    word = match.group(1)
    return word not in _NP_STOP and word not in _DETERMINERS and not word.isdigit()


def _valid_phrase(phrase: str) -> bool:
    if not phrase or phrase in _PRONOUNS:
        return False
    words = phrase.split()
    if words[-1] in _NOT_LANDMARK_HEADS or words[0] in _PRONOUNS:
        return False
    return any(ch.isalpha() for ch in phrase)


class RulesParser:
    """Deterministic instruction parser; ``parse(text) -> Plan`` or ``InstructionError``."""

    def __init__(self, speed_config: SpeedConfig | None = None) -> None:
        self.lexicon = SpeedLexicon(speed_config)
        self.config = self.lexicon.config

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
        norm = _normalize(text)
        if not norm or not re.search(r"\w", norm):
            raise InstructionError(
                "The instruction is empty; say where and how to drive, e.g. 'go slowly on the dirt road'."
            )
        drafts = [_Draft()]
        for sentence in _SPLIT_SENTENCES.split(norm):
            for clause in self._clauses(sentence):
                self._read_clause(clause, drafts)
        return self._finish(drafts, text)

    # ---------------------------------------------------------------------------------------
    def _clauses(self, sentence: str) -> list[str]:
        """Split a sentence at commas / 'then' / 'but', and at 'and' followed by a verb."""
        pieces = [p for p in _SPLIT_CLAUSES.split(sentence) if p and p.strip()]
        merged: list[str] = []
        for piece in pieces:
            piece = piece.strip()
            if merged and (
                _ALTERNATIVE.match(piece)
                and re.match(r"(?:or|otherwise|else|failing|if|alternatively)\b", piece)
            ):
                merged[-1] = merged[-1] + " , " + piece
                continue
            merged.append(piece)
        out: list[str] = []
        for piece in merged:
            parts = re.split(r"\s+and\s+(?=(?:" + "|".join(sorted(_VERBS)) + r")\b)", piece)
            out.extend(p for p in parts if p.strip())
        return out

    def _read_clause(self, clause: str, drafts: list[_Draft]) -> None:
        """Apply one clause to the drafts, splitting legs at its landmark trigger."""
        if _PARTICIPLE.match(clause) and self._last_target is not None:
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

    def _tail_actionable(self, drafts: list[_Draft], after: str) -> bool:
        """Whether the words after a landmark, up to the next trigger, say something to do."""
        following = self._find_trigger(after)
        tail = after if following is None else after[: following[1]]
        return self._items_at(drafts, tail).actionable()

    def _items_at(self, drafts: list[_Draft], text: str) -> _Items:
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

    def _apply(self, draft: _Draft, items: _Items) -> None:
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

    # ---------------------------------------------------------------------------------------
    def _find_trigger(self, clause: str) -> tuple[str, int, str, int] | None:
        """(kind, start, landmark, end) of the first landmark trigger in the clause, or None."""
        masked = self._mask_speeds(clause)
        best: tuple[str, int, str, int] | None = None
        candidates: list[tuple[str, re.Match[str]]] = []
        for match in _STOP_AT.finditer(masked):
            candidates.append(("stop", match))
        for match in _GOAL.finditer(masked):
            candidates.append(("goal", match))
        for kind, pattern in _TRIGGERS:
            for match in pattern.finditer(masked):
                candidates.append((kind, match))
        for kind, match in sorted(candidates, key=lambda c: (c[1].start(), -len(c[1].group(0)))):
            if best is not None and match.start() >= best[1]:
                break
            landmark, used = _noun_phrase(masked[match.end() :])
            if not _valid_phrase(landmark):
                continue
            if (
                kind in ("at", "to", "until")
                and self._is_terrain_phrase(landmark)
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
            if kind == "to":
                kind = "until"
            best = (kind, match.start(), landmark, match.end() + used)
        return best

    def _is_terrain_phrase(self, phrase: str) -> bool:
        """Whether a phrase names a surface to drive on (not a place like 'fork' or 'bridge')."""
        words = phrase.split()
        return bool(words) and words[-1] in _TERRAIN_HEADS and words[-1] not in _PLACE_HEADS

    def _mask_speeds(self, text: str) -> str:
        chars = list(text)
        for mention in self.lexicon.find_all(text):
            for i in range(mention.start, mention.end):
                chars[i] = _MASK
        return "".join(chars)

    # ---------------------------------------------------------------------------------------
    def _items(self, text: str, current: float | None = None) -> _Items:
        """Speeds, avoided and preferred terrains said in a stretch of text (no triggers).

        ``current`` is the speed in force before this text, for relative words ('faster').
        """
        items = _Items()
        if not text.strip():
            return items
        for mention in self.lexicon.find_all(text, current):
            items.speeds.append((mention.speed, mention.adverb))
        masked = self._mask_speeds(text)
        masked = _CONDITIONAL.sub(_MASK, masked)
        masked = self._take_avoid(masked, items)
        self._take_terrain(masked, items)
        if _CONTINUE.search(masked):
            items.continues = True
        if re.search(r"\b(?:stop|halt|park)\b", masked):
            items.stop = True
        return items

    def _phrase_list(self, text: str) -> tuple[list[str], int]:
        """Noun phrases joined by 'and' / 'or' / ',' at the start of text, and chars used."""
        phrases: list[str] = []
        pos = 0
        while True:
            phrase, used = _noun_phrase(text[pos:])
            if not _valid_phrase(phrase):
                break
            phrases.append(phrase)
            pos += used
            joiner = re.match(
                r"\s*(?:,\s*)?(?:or|and|nor|as\s+well\s+as|plus|,)\s+(?:also\s+)?(?:the\s+|any\s+)?(?!"
                + "|".join(sorted(_VERBS))
                + r"\b)",
                text[pos:],
            )
            if not joiner:
                break
            pos += joiner.end()
        return phrases, pos

    def _take_avoid(self, masked: str, items: _Items) -> str:
        for pattern in (_NEG_VERB, _NEG_NO, _AVOID):
            while True:
                match = pattern.search(masked)
                if match is None:
                    break
                phrases, used = self._phrase_list(masked[match.end() :])
                phrases = [p for p in phrases if p not in _PRONOUNS]
                end = match.end() + used
                masked = masked[: match.start()] + _MASK * (end - match.start()) + masked[end:]
                for phrase in phrases:
                    if phrase not in items.avoid:
                        items.avoid.append(phrase)
        return masked

    def _take_terrain(self, masked: str, items: _Items) -> None:
        found = False
        for match in _TERRAIN_CUE.finditer(masked):
            phrase, used = _noun_phrase(masked[match.end() :])
            if not _valid_phrase(phrase) or not self._plausible_terrain(match.group(0), phrase):
                continue
            found = True
            self._add_terrain(items, phrase)
            rest = masked[match.end() + used :]
            while True:
                alternative = _ALTERNATIVE.match(rest)
                if alternative is None:
                    break
                phrase2, used2 = _noun_phrase(rest[alternative.end() :])
                if not _valid_phrase(phrase2):
                    break
                self._add_terrain(items, phrase2)
                rest = rest[alternative.end() + used2 :]
        if not found:
            for match in re.finditer(r"(?:^|\s)((?:[\w']+\s+){0,3}?[\w']+)(?=\s|$)", masked):
                phrase, _ = _noun_phrase(match.group(1))
                if (
                    _valid_phrase(phrase)
                    and self._is_terrain_phrase(phrase)
                    and phrase.split()[-1] not in _HAZARD_HEADS
                ):
                    self._add_terrain(items, phrase)
                    break

    def _plausible_terrain(self, cue: str, phrase: str) -> bool:
        """Reject cue + object pairs that are not a surface ('take a break', 'in front')."""
        cue = " ".join(cue.split())
        words = phrase.split()
        if words[-1] in _NOT_TERRAIN_OBJECTS:
            return False
        if cue in ("in", "up", "down", "enter", "entering", "join", "joining"):
            return words[-1] in _TERRAIN_HEADS
        return words[-1] not in _POSITION_WORDS

    def _add_terrain(self, items: _Items, phrase: str) -> None:
        if phrase not in items.terrain and phrase not in items.avoid:
            items.terrain.append(phrase)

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
                    Leg(terrain=terrain, avoid=avoid, speed=speed, adverb=adverb, until=draft.until)
                )
            except ValidationError as exc:
                raise InstructionError(
                    f"The instruction gives a leg that cannot be driven ({exc.errors()[0]['msg']}); rephrase it."
                ) from None
        return Plan(legs=legs)
