"""The words of spoken amendments: safety, resume and confirmation words, the speed cues,
cancel forms, and the rewrites that put other people's phrasings into the editor's grammar.

``PlanEditor`` reads every utterance through ``words`` and ``rewrite`` before it parses it:

- a negated speed-up ("not so fast", "too fast", "don't go so quickly") is a slower request,
  and "don't go faster" / "don't speed up" asks for no change: never for more speed;
- a turn said after the road ("take the road on the right") is the turn word before it
  ("take the right road"), and a landmark clause said first ("at the fork, ...") is one
  clause with the rest, as the parser reads a turn only in a clause that names a landmark;
- "pull up beside the water tower" is a stop there;
- other forms of an amendment's verbs ("gets off the grass") are the verb.

``known_terrain`` says whether a terrain phrase names a surface the robot knows (the parser's
surface words, the segmenter's names for its classes and the WordNet lexicon beside them),
so a misheard "Stay clear of the glass." is refused instead of read as a move onto glass.
"""

from __future__ import annotations

import re

from adverbnav.language.cues import ADJECTIVE_STOPS, TERRAIN_HEADS, word_set
from adverbnav.perception.synonyms import HELD_OUT_NAMES, LEXICON, TRAIN_NAMES
from adverbnav.sim.classes import TERRAIN_MATERIALS

__all__ = [
    "CANCEL",
    "CONFIRM_PHRASES",
    "FASTER",
    "HALF",
    "IGNORE",
    "NEW_PLAN",
    "NEW_PLAN_LEAD",
    "NOT_FASTER",
    "RESUME_PHRASES",
    "SLOWER",
    "STOP_AT",
    "STOP_PLACE",
    "STOP_WORDS",
    "SURFACE_VERB",
    "confirms",
    "ends_in_cancel",
    "known_terrain",
    "only",
    "rewrite",
    "unknown_terrains",
    "words",
]

STOP_WORDS = ("stop", "halt", "wait", "whoa")
RESUME_PHRASES = ("carry on", "continue", "go on", "go ahead", "keep going", "resume", "go")
CONFIRM_PHRASES = (
    "yes", "yeah", "yep", "yup", "confirm", "confirmed", "do it", "correct", "yes it is",
    "that's right", "that is right", "that's correct", "sure", "affirmative",
)  # fmt: skip
_YES_LEAD = word_set("yes yeah yep yup aye sure correct affirmative absolutely exactly definitely")
_YES_TAIL = word_set(
    """
    yes yeah yep spot on that that's is it exactly right correct please do go for absolutely
    indeed perfect good great fine what i said meant mean want wanted sounds
    thanks thank mate definitely of course the one one's sir
    """
)
_ASSENT = re.compile(r"^(?:(?:oh|uh|um|er|ah|mm|hm|mhm|huh|well|ok|okay|right)\s+)+")
"""Sounds of assent or hesitation before a yes ("uh huh, exactly", "mm-hm, yes")."""
_AGREE = re.compile(
    r"^(?:(?:yes|yeah|yep)\s+)?(?:that's\s+(?:it|the\s+one|what\s+i\s+(?:want|wanted|meant|mean))"
    r"|do\s+that|that\s+one)$"
)
"""A plain agreement, alone or after a yes ("that's the one", "yeah, do that")."""
_FILLER = r"(?:ok(?:ay)?|now|please|again|robot|and|right|yes|hey|oh)"
_LEAD = r"(?:(?:no|oh|oops|actually|sorry|wait|okay|ok|please|hey|hmm|um|er|my\s+mistake),?\s+)*"
"""Words a cancel may start with ("actually, undo the last change")."""
_LAST_CHANGE = r"(?:last|previous|latest)\s+(?:change|one|amendment|thing|instruction|command)"
_ONE_CANCEL = (
    r"(?:(?:cancel|undo|scratch|forget|ignore)\s+"
    rf"(?:(?:the|my)\s+{_LAST_CHANGE}|that(?:\s+{_LAST_CHANGE})?|{_LAST_CHANGE})"
    r"|cancel|undo(?:\s+it)?|never\s*mind|forget\s+it"
    r"|(?:ignore|forget|undo|cancel|scratch|disregard)\s+what\s+i\s+(?:just\s+)?(?:said|told\s+you)"
    rf"|take\s+(?:that|it)(?:\s+{_LAST_CHANGE})?\s+back"
    r"|(?:put|leave)\s+it\s+(?:back\s+)?(?:the\s+way|as|how)\s+it\s+was(?:\s+before)?|put\s+it\s+back"
    r"|forget\s+i\s+said\s+anything"
    r"|go\s+back\s+to\s+the\s+(?:old|previous|last)\s+plan|as\s+you\s+were"
    r"|reverse\s+(?:that|it)|i\s+misspoke|belay\s+that"
    r"|(?:let's\s+|let\s+us\s+)?(?:keep|go\s+back\s+to|stick\s+(?:with|to)|return\s+to|back\s+to)"
    r"\s+(?:the\s+plan|what|how)\s+(?:we|you)\s+had(?:\s+(?:it|before|earlier))*(?:\s+that)?)"
)
CANCEL = re.compile(rf"^{_LEAD}{_ONE_CANCEL}(?:\s+{_ONE_CANCEL})*(?:\s+please)?$")
"""The whole utterance is a cancel, said once or twice over ("scratch that, ignore what I
just said"): back to the plan before the last amendment."""
IGNORE = re.compile(r"^(?:ignore|disregard)\b")
"""An utterance that starts as a retraction: never read as a change when it is no clear
cancel (Whisper's "Ignore what time goes to sand." for "ignore what I just said")."""
SLOWER = re.compile(r"\b(slower|slow down|slowly|half speed|less fast|ease off)\b")
FASTER = re.compile(r"\b(faster|speed up|quicker|more quickly|hurry)\b")
HALF = re.compile(r"\b(?:half\s+(?:the\s+)?|halve\s+(?:your|the|its)\s+)(?:speed|pace)\b")
_SLOW_IT = re.compile(r"\bslow\s+it(?:\s+down)?\b")
_QUICK = r"(?:fast|faster|quick|quicker|quickly|rapidly|speedily)"
NOT_FASTER = re.compile(
    r"\b(?:do\s+not|don't|dont|never)\s+(?:go\s+|drive\s+)?(?:any\s+)?(?:faster|quicker)\b"
    r"(?!\s+than)|\b(?:do\s+not|don't|dont|never)\s+(?:speed\s+up|hurry)\b"
)
"""Asks for no more speed ("don't go faster"): read as no change of speed at all."""
_NOT_SO_FAST = re.compile(
    rf"\b(?:(?:not|do\s+not|don't|dont|never)\s+(?:go\s+|drive\s+|be\s+)?(?:so|too|as|that)\s+"
    rf"{_QUICK}|too\s+{_QUICK})\b"
)
"""A speed-up word negated or "too fast": asks for less speed."""
_SIDE_HEADS = "|".join(sorted(TERRAIN_HEADS | {"branch", "way"}, key=len, reverse=True))
_ON_THE_SIDE = re.compile(
    rf"\b(the|a)\s+((?:\w+\s+)??(?:{_SIDE_HEADS}))\s+(?:on|to)\s+(?:the|your)\s+"
    r"(left|right)(?:\s+hand\s+side|\s+side)?\b"
)
""""the road on the right", "the sandy road on the left", "the grass on your right": the side
word before the terrain ("the right sandy road")."""
_LEAD_PLACE = re.compile(r"^((?:at|after|when|once|past|before)\b[^,]*),\s*")
"""A landmark clause said first ("at the fork, take the left road"): one clause with the rest,
so the parser reads the turn of "the left road" as said at the landmark."""
_VERB_FORMS = {
    f: base
    for base, forms in (
        ("get", "gets getting got"), ("stay", "stays staying stayed"),
        ("keep", "keeps kept"), ("take", "takes taking took"), ("drive", "drives drove"),
    )
    for f in forms.split()
}  # fmt: skip
"""Other forms of the verbs of an amendment ("gets off the grass" as heard), read as the base."""
_VERB_FORM = re.compile(rf"\b({'|'.join(_VERB_FORMS)})\b")
_NEW_PLAN_WORDS = (
    r"(?:(?:a\s+)?(?:(?:totally|completely|entirely|brand|whole|all)\s+)?new\s+(?:plan|route)"
    r"|change\s+o[fn]\s+plans?|instead|forget the old plan)"
)
NEW_PLAN = re.compile(rf"^{_NEW_PLAN_WORDS}\b")
"""An utterance that starts so is a whole new instruction."""
NEW_PLAN_LEAD = re.compile(rf"^\W*{_NEW_PLAN_WORDS}\b\W*")
"""The lead words of a new instruction, with their punctuation, dropped before the parse
("New route, take the gravel road": "new route" is no terrain of the new plan)."""
STOP_PLACE = r"(?:at|when|by|near|next\s+to|beside|close\s+to|once|after|before|in\s+front\s+of)"
"""The words after a stop word that make it a stop at a landmark ("stop next to the truck")."""
STOP_AT = re.compile(rf"\b(?:stop|halt|park)\s+{STOP_PLACE}\b")
_PULL_UP = re.compile(
    r"\b(?:pull\s+(?:up|over|in)|park\s+up|finish(?:\s+up)?|end\s+up|wrap\s+(?:it\s+)?up"
    r"|(?:end|finish)\s+(?:the|your|this|our)\s+(?:run|drive|trip|route|journey))"
    rf"(?=\s+{STOP_PLACE}\b)"
)
""""pull up beside the water tower", "pull over at the tent", "finish at the gate", "end the
run at the shed", "wrap it up at the shed": a stop there."""
_SIDE_AT_ONTO = re.compile(
    r"\b(?:turn|go|bear|veer|(?:take|make|hang)\s+a)\s+(?P<side>left|right)\s+"
    r"(?P<place>(?:at|after|by|past)\s+.+?)\s+(?:onto|on\s+to|into)\s+(?:the\s+)?(?P<road>.+)$"
)
""""take a right at the pump house onto the concrete path": at the pump house take the right
concrete path."""
_PLACE_THEN_STOP = re.compile(
    r"^(?:at|when|once)\s+(?:you\s+(?:reach|get\s+to|see|come\s+to|arrive\s+at)\s+)?"
    r"(?P<place>(?:(?!\b(?:and|then|take|go|drive|turn|keep|stay)\b)[^,])+?),?\s+"
    r"(?:stop|halt|park|pull\s+(?:up|over))(?:\s+(?:it|right))?"
    r"(?:\s+(?:there|here))?(?:\s+please)?\W*$"
)
""""when you reach the water tower, pull up there": a stop at the place said first."""
_REASON_AFTER = re.compile(
    r"\b(grass|road|mud|path|water|sand|snow|gravel|track|trail|asphalt|concrete|dirt)[\s,]+"
    r"(?:it|that|they)(?:'s|'re|\s+(?:is|are|was|hides|has|looks|seems|gets))\b.*$"
)
""""avoid the tall grass, it hides rocks": the reason after the terrain is dropped."""
_WIDE_BERTH = re.compile(r"\bgive\s+(the\s+[\w\s]+?)\s+a\s+wide\s+berth\b")
""""give the tall grass a wide berth": avoid it."""
_HERE = re.compile(
    r"\s+(?:on|along|for|over|through|across|up|down|around|in)\s+(?:this|these|the\s+next)\s+"
    r"(?P<what>\w+)\b"
)
""""go slower on this stretch", "over these ruts", "on this slope": where the car is now,
which an amendment changes anyway; dropped unless it names a surface ("on this gravel")."""
_REASON_CLAUSE = re.compile(
    r",\s*(?:(?:the|this|that)\s+(?:\w+\s+){0,2}?(?:is|are|was|looks|seems|feels|gets)"
    r"|it's|it\s+is|that's|there's|they're)\b[^,]*$"
)
""""give it more speed, the ground is firm here": a reason said after the change (only in the
punctuated reading), dropped."""
SURFACE_VERB = re.compile(
    r"\b(?:take|taking|follow|use|stick|keep|stay|switch|change|move|get|go|drive|head|prefer|"
    r"choose|pick|try|ride|cross|turn|steer|join|hop|jump|bear|veer|swing|enter|travel|roll|"
    r"cruise|continue|proceed|remain|return|make|aim|back|rather)\b"
)
"""A verb that takes a surface ("take the gravel road", "stick to the grass"). A new surface
heard without one ("can you build up the mud", Whisper's reading of "keep out of the mud") is
asked back, not applied."""
_NUMBER_WORDS = r"(?:\d+(?:\.\d+)?|one|two|three|four|five|half|and|a|point|\s)+"
_TOO_MUCH_TRY = re.compile(
    r"^.*?\btoo\s+(?:much|fast|quick)\b[\s,]*(?:so\s+)?(?:try|make\s+it|do|go)\s+"
    rf"(?P<new>{_NUMBER_WORDS}?)(?:\s+(?:metres?|meters?)\s+(?:per|a)\s+second)?\W*$"
)
""""three metres a second is too much, try two and a half": that number, in metres per
second."""
_HALF_HEARD = re.compile(
    r"\b(?:(?P<two>to|too)(?=,?\s+and\s+(?:a|the)\s+half\b)|and\s+the\s+half)\b"
)
"""Whisper's "try to, and a half" (two and a half) and "one and the half" (one and a half)."""
_ONTO_HEARD = re.compile(
    r"\b(?:turn|bear|bare|go|veer|swing)\s+(?P<side>left|right)\s+(?:on\s+)?(?:until|till|til)\b"
)
"""Whisper's "turn left until the gravel road", "bare left on till the dirt road": onto it."""
_PAST_FIRST = re.compile(r"^past\b")
""""past the big tree, take the sandy road": after it."""
_FORKS = re.compile(
    r"\b(?:when|where|once)\s+(?:the\s+)?(road|path|track|trail|lane|way)\s+"
    r"(?:forks|splits|branches)\b"
)
""""when the road forks": at the fork (the noun names what "the left one" is)."""
_THE_SIDE_ONE = re.compile(r"\b(the|a)\s+(left|right)(?:\s+hand)?\s+one\b")

_TERRAIN_CLASSES = (*TERRAIN_MATERIALS, "road")
_SURFACE_WORDS = frozenset(
    name.split()[-1]
    for names in (
        _TERRAIN_CLASSES,
        *(TRAIN_NAMES.get(k, ()) for k in _TERRAIN_CLASSES),
        *(HELD_OUT_NAMES.get(k, ()) for k in _TERRAIN_CLASSES),
    )
    for name in names
)
_SURFACE_WORDS |= {k.split()[-1] for k, v in LEXICON.items() if v.split()[-1] in _SURFACE_WORDS}
"""Heads of the segmenter's names for its terrain classes, and of the WordNet lexicon's words
that mean one of them ("soil" for dirt, "sward" for grass)."""


def confirms(text: str) -> bool:
    """True when ``text`` (as ``words`` gives it) says yes and nothing else: after sounds of
    assent ("uh huh"), a confirmation phrase, a plain agreement ("that's the one"), or a yes
    followed only by words that agree ("yes, spot on"). A "no" or a "not" is never a yes."""
    text = _ASSENT.sub("", text)
    said = text.split()
    if not said or {"no", "not", "nope", "don't", "never", "wrong"} & set(said):
        return False
    if only(text, CONFIRM_PHRASES) or _AGREE.match(text):
        return True
    return said[0] in _YES_LEAD and all(w in _YES_TAIL for w in said[1:])


def ends_in_cancel(text: str) -> bool:
    """True when the last clause of ``text`` (as heard, with its punctuation) is a whole cancel
    ("I'll kill it, ignore my last change." as Whisper heard "Actually, ignore my last
    change."). Only asked of a reading that names nothing else."""
    clauses = [c for c in re.split(r"[,.;:!?]", text) if c.strip()]
    return len(clauses) > 1 and CANCEL.fullmatch(words(clauses[-1])) is not None


def words(text: str) -> str:
    """Lower case, punctuation to spaces (a decimal point between digits kept: "2.5"),
    whitespace squeezed."""
    return " ".join(re.sub(r"(?!(?<=\d)\.(?=\d))[^\w'/ ]+", " ", text.lower()).split())


def only(text: str, phrases: tuple[str, ...]) -> bool:
    """True when ``text`` is one of ``phrases`` (repeated or with filler words around it)."""
    alternatives = "|".join(re.escape(p) for p in sorted(phrases, key=len, reverse=True))
    return re.fullmatch(rf"(?:(?:{_FILLER}|{alternatives})\s*)+", text) is not None and any(
        re.search(rf"\b{re.escape(p)}\b", text) for p in phrases
    )


def rewrite(text: str) -> str:
    """``text`` (as ``words`` gives it, or lower case) in the editor's grammar: "slow it" is
    "slow down", a negated speed-up is "slower" (or no speed at all), a turn said after the
    road comes before it, "when the road forks ... the left one" is "at the fork ... the left
    road", a landmark clause said first loses its comma ("past" first is "after") or, before a
    bare stop, becomes "stop at" it, "pull up", "pull over", "finish" or "end up" at a place
    is "stop", a reason said after a terrain ("it hides rocks") or after a comma ("the ground
    is firm here") is dropped, "give X a wide berth" is "avoid X", where the car is now ("on
    this stretch", "over these ruts") is dropped, "take a right at X onto Y" is "at X take the
    right Y", "N is too much, try M" is M metres per second, "to, and a half" and "one and the
    half" are two and a half and one and a half, "turn left until the X" is onto it, and other forms of the verbs are the verb."""
    text = _SLOW_IT.sub("slow down", text)
    text = _REASON_AFTER.sub(r"\1", text)
    text = _WIDE_BERTH.sub(r"avoid \1", text)
    text = _HERE.sub(lambda m: m.group(0) if m.group("what") in _SURFACE_WORDS else "", text)
    text = _REASON_CLAUSE.sub("", text)
    text = _ONTO_HEARD.sub(r"turn \g<side> onto", text)
    text = _SIDE_AT_ONTO.sub(r"\g<place> take the \g<side> \g<road>", text)
    text = _HALF_HEARD.sub(lambda m: "two" if m.group("two") else "and a half", text)
    text = _TOO_MUCH_TRY.sub(r"\g<new> metres per second", text)
    fork = _FORKS.search(text)
    if fork:
        noun = fork.group(1) if fork.group(1) != "way" else "road"
        text = _FORKS.sub("at the fork", text)
        text = _THE_SIDE_ONE.sub(lambda m: f"{m.group(1)} {m.group(2)} {noun}", text)
    text = NOT_FASTER.sub("", text)
    text = _NOT_SO_FAST.sub("slower", text)
    text = _ON_THE_SIDE.sub(lambda m: f"{m.group(1)} {m.group(3)} {m.group(2)}", text)
    text = _PLACE_THEN_STOP.sub(r"stop at \g<place>", text)
    text = _LEAD_PLACE.sub(r"\1 ", _PAST_FIRST.sub("after", text))
    text = _PULL_UP.sub("stop", text)
    return _VERB_FORM.sub(lambda m: _VERB_FORMS[m.group(1)], text)


_NAME_WORDS = frozenset(
    word
    for names in (
        _TERRAIN_CLASSES,
        *TRAIN_NAMES.values(),
        *HELD_OUT_NAMES.values(),
        LEXICON.keys(),
    )
    for name in names
    for word in name.split()
)
_TERRAIN_MODIFIERS = (
    _NAME_WORDS
    | ADJECTIVE_STOPS
    | word_set(
        """
        old new wide narrow broad main small big little large long short rough smooth dry wet
        muddy dusty rocky stony sandy grassy gravelly paved unpaved flat steep bumpy soft hard
        firm loose packed clean open other same nearest closest second third near far middle
        upper lower higher dark light green brown grey gray yellow white black red blue orange
        pink purple silver tan
        """
    )
)
"""Words a terrain phrase may carry before its head: the words of the segmenter's names and
the lexicon, turn and order words, colours and plain describing adjectives."""


def known_terrain(phrase: str) -> bool:
    """True when the head of ``phrase`` is a surface the robot knows a name for and every word
    before it describes one, so a misheard "win road" or "undo gravel road" is refused."""
    said = phrase.split()
    if not said:
        return False
    head, before = said[-1], said[:-1]
    known_head = head in TERRAIN_HEADS or head in _SURFACE_WORDS
    return known_head and all(w in _TERRAIN_MODIFIERS or w in TERRAIN_HEADS for w in before)


def unknown_terrains(legs: list) -> list[str]:
    """The preferred and avoided terrain phrases of ``legs`` that ``known_terrain`` refuses."""
    said = [p for leg in legs for p in (*leg.terrain, *leg.avoid)]
    return list(dict.fromkeys(p for p in said if not known_terrain(p)))
