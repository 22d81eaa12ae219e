"""The rules parser's vocabulary: word families, cue patterns and noun-phrase helpers.

Word sets name what a word can be in a driving instruction (a verb that starts a command, a
head noun of a terrain or of a place, a word that cannot end a landmark); the patterns find
the cues around them (landmark triggers, avoid phrases, terrain cues, turns, alternatives).
``noun_phrase`` reads the noun phrase at the start of a text, the way the parser takes the
object of every cue.
"""

from __future__ import annotations

import re
import unicodedata

from adverbnav.plan import normalize_phrase

__all__ = [
    "ADJECTIVE_STOPS",
    "ALTERNATIVE",
    "AVOID",
    "CONDITIONAL",
    "CONTINUE",
    "CORE_STOP",
    "DETERMINERS",
    "FILLERS",
    "GOAL",
    "HAZARD_HEADS",
    "LANDMARK_VERBS",
    "MASK",
    "NEG_NO",
    "NEG_VERB",
    "NOT_LANDMARK_HEADS",
    "NOT_TERRAIN_OBJECTS",
    "NP_STOP",
    "PARTICIPLE",
    "PLACE_HEADS",
    "POSITION_WORDS",
    "PRONOUNS",
    "SPLIT_CLAUSES",
    "SPLIT_SENTENCES",
    "STOP_AT",
    "TERRAIN_CUE",
    "TERRAIN_HEADS",
    "TRAILING_NOUNS",
    "TRIGGERS",
    "TURN",
    "TURN_ADJECTIVE",
    "UNTIL_VERBS",
    "VERBS",
    "next_is_noun",
    "normalize",
    "noun_phrase",
    "valid_phrase",
    "word_set",
]

MASK = "\x00"
"""Marks characters already read (speeds, avoid phrases, turns): no cue may use them."""


def word_set(text: str) -> frozenset[str]:
    """A set of words written as one whitespace-separated block."""
    return frozenset(text.split())


FILLERS = re.compile(
    r"\b(?:please|kindly|okay|ok|alright|all right|um+|uh+|er|hey robot|hey|robot|"
    r"i want you to|i'd like you to|i would like you to|could you|can you|would you|"
    r"you should|you must|you need to|make sure to|make sure you|try to|be sure to|"
    r"go ahead and|i need you to|let's|lets)\b"
)

VERBS = word_set(
    """
    go drive take keep stay stop turn head continue proceed move follow use switch slow
    speed avoid reach make get ride travel cruise roll navigate steer change merge join
    enter cross watch look be try do don't dont never carry hold maintain remain resume
    accelerate decelerate brake park halt wait come hurry rush crawl inch pick prefer choose
    stick start begin set leave exit return pull finish end bear veer swing ease reduce
    increase lower raise push run walk hop jump let when once until till after then also finally
    afterwards next
    """
)
NP_STOP = (
    word_set(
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
    | VERBS
)
ADJECTIVE_STOPS = {"left", "right", "first", "next", "last", "straight", "back", "up", "down"}
TRAILING_NOUNS = {"stop", "park", "turn", "crossing", "end", "start", "pass"}
NOT_TERRAIN_OBJECTS = word_set(
    """
    break care turn left right look photo picture rest moment second minute chance breath
    step easy note time lead wheel shortcut route way instructions advice signs sign rules
    """
)
CORE_STOP = word_set(
    """
    when once until till after then also finally afterwards next be do don't dont never let
    avoid slow speed try
    """
)
DETERMINERS = {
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
PRONOUNS = {"it", "them", "this", "that", "there", "here", "me", "us", "one", "him", "her"}
NOT_LANDMARK_HEADS = word_set(
    """
    while bit moment second seconds minute minutes time times end start beginning least most
    first last once all speed pace rate velocity same point meters metres meter metre feet
    yards miles kilometers kilometres m km way left right half quarter passing nearby there
    """
)
PLACE_HEADS = word_set(
    """
    fork junction intersection bend corner crossing bridge edge cliff drop hill mountain pass
    river lake pond creek stream ditch curb kerb puddle lot parking
    """
)
"""Heads that TERRAIN_HEADS shares with places a landmark clause may name."""
HAZARD_HEADS = word_set(
    """
    water river stream creek pond lake swamp marsh bog hill slope edge drop ditch embankment bank
    """
)
"""Heads never taken as a preferred terrain without an explicit cue ('on', 'take')."""
POSITION_WORDS = word_set("side top foot own course front middle")
TERRAIN_HEADS = word_set(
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
LANDMARK_VERBS = (
    r"(?:you\s+|we\s+|it\s+|the\s+robot\s+|the\s+car\s+)?(?:can\s+|could\s+|will\s+|'ll\s+)?"
    r"(?:have\s+|'ve\s+|ve\s+|are\s+|'re\s+|re\s+|get\s+|got\s+|have\s+got\s+|is\s+|'s\s+)?"
    r"(?:past|beyond|see|sees|seen|spot|spots|spotted|reach|reaches|reached|reaching|pass|passes|passed|passing|"
    r"get\s+to|gets\s+to|got\s+to|getting\s+to|come\s+to|comes\s+to|coming\s+to|arrive\s+at|"
    r"arrives\s+at|arrived\s+at|arriving\s+at|hit|hits|encounter|encounters|encountered|meet|"
    r"find|notice|notices|noticed|approach|approaches|approaching|come\s+across|make\s+it\s+to|"
    r"go\s+past|drive\s+past|gone\s+past|driven\s+past|get\s+past|got\s+past|cross|crossed|"
    r"level\s+with|next\s+to|beside|near|close\s+to|at|by|seeing|spotting|sighting|sight)\s+"
)
UNTIL_VERBS = (
    r"(?:you\s+|we\s+|it\s+)?(?:can\s+|could\s+)?(?:have\s+|'ve\s+|are\s+|'re\s+|get\s+)?"
    r"(?:see|spot|reach|reaching|get\s+to|come\s+to|arrive\s+at|pass|passed|passing|hit|"
    r"encounter|approach|find|make\s+it\s+to|go\s+past|are\s+at|at|near|next\s+to|close\s+to|"
    r"seeing|spotting|getting\s+to|arriving\s+at|coming\s+to|come\s+across|level\s+with|beside|"
    r"in\s+front\s+of|notice|sight)\s+"
)
TRIGGERS = [
    ("until", re.compile(rf"\b(?:up\s+)?(?:until|till|til|'til)\s+(?:{UNTIL_VERBS})?")),
    (
        "until",
        re.compile(
            r"\b(?:look|looking|watch|keep\s+an\s+eye|keep\s+your\s+eyes\s+peeled)\s+(?:out\s+)?for\s+"
        ),
    ),
    (
        "until",
        re.compile(
            r"\b(?:you|we)\s+(?:will|should|shall|are\s+going\s+to|can|may|might)\s+"
            r"(?:see|reach|come\s+to|find|get\s+to|pass|spot|arrive\s+at|come\s+across)\s+"
        ),
    ),
    (
        "via",
        re.compile(
            r"\b(?:pass(?:es|ed|ing)?\s+by|passing|pass|go(?:ing)?\s+by|driv(?:e|ing)\s+by|"
            r"walk(?:ing)?\s+by)\s+"
        ),
    ),
    (
        "past",
        re.compile(
            r"\b(?:go|drive|keep\s+going|keep\s+driving|continue|head|walk|move|roll|carry\s+on|"
            r"ride|travel)\s+(?:straight\s+|on\s+)?past\s+"
        ),
    ),
    ("to", re.compile(r"\b(?:enter|entering)\s+")),
    ("to", re.compile(r"\btowards?\s+")),
    ("to_after", re.compile(r"\s(?:all\s+the\s+way\s+)?to\s+")),
    (
        "until",
        re.compile(r"^\s*(?:and\s+)?(?:reach|find|see|spot|come\s+to|get\s+to|arrive\s+at)\s+"),
    ),
    ("to", re.compile(r"^\s*(?:and\s+)?(?:straight\s+)?(?:on\s+)?(?:to|towards?)\s+")),
    (
        "until",
        re.compile(r"\b(?:as\s+far\s+as|all\s+the\s+way\s+(?:to|up\s+to)|up\s+to)\s+(?:the\s+)?"),
    ),
    (
        "when",
        re.compile(
            rf"\b(?:when|once|as\s+soon\s+as|whenever|the\s+moment|right\s+after|just\s+after|soon\s+after|"
            rf"after|upon|on|by\s+the\s+time|the\s+instant|immediately\s+after|directly\s+after|"
            rf"as)\s+{LANDMARK_VERBS}"
        ),
    ),
    (
        "when",
        re.compile(
            r"\b(?:right\s+|just\s+|immediately\s+|directly\s+|shortly\s+)?(?:after|past\s+the\s+point\s+of)\s+"
        ),
    ),
    ("when", re.compile(r"\b(?:once|when)\s+(?=(?:the|a|an)\s)")),
    (
        "at",
        re.compile(
            r"\b(?:(?<!keep\s)(?<!bear\s)(?<!turn\s)(?<!veer\s)(?<!stay\s)(?<!go\s)(?<!head\s)"
            r"(?<!a\s)(?<!the\s)(?<!another\s)right\s+|just\s+)?at\s+"
        ),
    ),
    (
        "to",
        re.compile(
            r"\b(?:go|drive|head|continue|proceed|travel|ride|move|make\s+your\s+way|get|roll|cruise|"
            r"walk|trot|jog|run|"
            r"keep\s+going|keep\s+driving|carry\s+on|navigate|return|come|go\s+on|go\s+all\s+the\s+way)"
            r"\s+(?:\w+\s+){0,2}?(?:to|towards?|up\s+to)\s+"
        ),
    ),
]
STOP_AT = re.compile(
    r"\b(?:stop|stopping|halt|halting|park|come\s+to\s+a\s+(?:stop|halt)|pull\s+over|finish|end\s+up|"
    r"end|wait)"
    r"(?:\s+(?:the\s+car|the\s+robot|driving|moving|completely|fully|right))?\s+"
    r"(?:at|by|near|next\s+to|beside|in\s+front\s+of|before|close\s+to|when|once|as\s+soon\s+as|"
    rf"after|upon|on\s+reaching|right\s+at|just\s+before|just\s+after)\s+(?:{UNTIL_VERBS})?"
)
GOAL = re.compile(
    r"\b(?:your\s+|the\s+|our\s+)?(?:goal|destination|target|finish|final\s+stop)\s+(?:is|will\s+be)\s+(?:at\s+)?"
)
CONTINUE = re.compile(
    r"\b(?:continue|keep\s+going|keep\s+driving|keep\s+moving|carry\s+on|go\s+on|proceed|"
    r"move\s+on|press\s+on|push\s+on|resume|keep\s+on)\b"
)
AVOID = re.compile(
    r"\b(?:avoid|avoiding|mind|stay\s+(?:off|away\s+from|clear\s+of|out\s+of)|"
    r"(?:stay|keep)\s+well\s+(?:away\s+from|clear\s+of)|"
    r"staying\s+(?:off|away\s+from|clear\s+of|out\s+of)|keep\s+(?:off|away\s+from|clear\s+of|out\s+of)|"
    r"keeping\s+(?:off|away\s+from|clear\s+of|out\s+of)|steer\s+clear\s+of|steering\s+clear\s+of|"
    r"(?:keep|keeping|get|getting)\s+(?:the\s+(?:wheels|tyres|tires|car|robot|rover|vehicle)|it|us)"
    r"\s+(?:off|away\s+from|clear\s+of|out\s+of)|"
    r"get\s+off|not\s+on|never\s+on|rather\s+than|instead\s+of|not|without\s+touching|"
    r"without\s+driving\s+on|without\s+going\s+on|away\s+from)\s+"
)
NEG_VERB = re.compile(
    r"\b(?:don't|do\s+not|dont|never|don\s+t|not|no)\s+(?:ever\s+)?(?:drive|go|ride|get|step|enter|touch|"
    r"cross|use|head|move|wander|roll|turn|veer|stray|drive|travel|take|follow|choose|pick|"
    r"leave\s+\w+\s+for)\s*"
    r"(?:on(?:to)?|into|in|over|through|across|along|onto|off\s+onto)?\s+"
)
NEG_NO = re.compile(r"\bno\s+(?:driving|going)\s+(?:on|onto|in|into|over|through)\s+")
TERRAIN_CUE = re.compile(
    r"\b(?:on|onto|on\s+to|along|over|across|through|via|down|up|following|taking|using|"
    r"take|follow|use|choose|pick|prefer|preferring|keep\s+to|stick\s+to|stick\s+with|stay\s+on|"
    r"stay\s+in|keep\s+on|remain\s+on|drive\s+in|switch\s+to|switching\s+to|change\s+to|"
    r"move\s+to|move\s+onto|get\s+on|get\s+onto|turn\s+onto|turn\s+into|turn\s+on\s+to|"
    r"head\s+onto|head\s+for|join|joining|enter|entering|merge\s+onto|go\s+for|opt\s+for|"
    r"get\s+back\s+on|back\s+on|back\s+onto|return\s+to|go\s+back\s+to|stay\s+with|ride|"
    r"cross|crossing|traverse|in)\s+"
)
ALTERNATIVE = re.compile(
    r"^\s*(?:,\s*)?(?:or\s+else|or\s+if\s+(?:it\s+is|it's|that\s+is|that's)\s+\w+\s*,?|or|and|otherwise|else|"
    r"failing\s+that|if\s+not|alternatively|and\s+otherwise|but\s+if\s+(?:it\s+is|it's|that\s+is|that's)\s+\w+\s*,?|"
    r"if\s+(?:it\s+is|it's|that\s+is|that's|the\s+road\s+is)\s+\w+\s*,?|"
    r"or\s+on|or\s+onto|or\s+take|or\s+use|or\s+the|or\s+along|else\s+on|otherwise\s+on|"
    r"otherwise\s+take|otherwise\s+use|and\s+on|and\s+onto|as\s+a\s+(?:backup|fallback)|"
    r"or\s+at\s+least|or\s+maybe)\s*,?\s*(?:take\s+|use\s+|on\s+|onto\s+|along\s+|the\s+)?"
)
CONDITIONAL = re.compile(
    r"\b(?:if|when|where|whenever|wherever)\s+(?:it\s+is\s+|it's\s+|that's\s+|that\s+is\s+|the\s+\w+\s+is\s+|you\s+can\b|possible\b|"
    r"blocked\b|available\b|needed\b|necessary\b|there\s+is\s+one\b|it\s+exists\b)"
    r"(?:\s*(?:blocked|closed|impassable|available|possible|there|free|open|clear|not\s+\w+|"
    r"too\s+\w+|\w+ed))?"
)
PARTICIPLE = re.compile(
    r"\s*(?:while\s+|and\s+)?(?:staying|keeping|sticking|remaining|avoiding|using|following|"
    r"driving|going|moving|travelling|traveling)\b"
)
TURN = re.compile(
    r"\b(?:(?:take|make|hang|do|bang|pull)\s+(?:a|the|another)\s+(?P<a>left|right)"
    r"(?:\s+turn)?(?!\s+(?:road|path|track|trail|branch|lane|way|fork|hand))\b|"
    r"(?:turn|keep|bear|veer|stay|go|head|swing|fork|branch|steer)\s+(?P<b>left|right)"
    r"(?!\s+(?:road|path|track|trail|branch|lane|way))\b)"
)
TURN_ADJECTIVE = re.compile(
    r"\b(?:the\s+)?(?P<c>left|right)(?:\s+hand)?(?=\s+(?:road|path|track|trail|branch|fork|lane|way)\b)"
)
SPLIT_SENTENCES = re.compile(r"(?<!\d)[.!?;:]+(?!\d)|[.!?;:]+(?=\s|$)|\n+")
SPLIT_CLAUSES = re.compile(
    r"\s*,\s*(?:and\s+then|and|then|but|so)?\s*|\s+(?:and\s+then|then|but\s+then|but|"
    r"after\s+that|afterwards|afterward|and\s+after\s+that|next|finally|and\s+finally|"
    r"and\s+later|later|thereafter)\s+"
)


def normalize(text: str) -> str:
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
    text = FILLERS.sub(" ", text)
    return re.sub(r"[ \t\r\f\v]+", " ", text).strip()


_SIDE_NEXT = re.compile(r"\s*(?:left|right)\b")
"""A side after "turn" makes it the verb: "at the fork turn left" is no landmark "fork turn"."""
_IN_THE_WAY = re.compile(r"in\s+the\s+(?:road|path|track|trail|lane)\b")
_WAY_FEATURES = {"fork", "bend", "split", "curve", "kink", "dip", "bump", "branch"}
"""A fork in the road is one landmark: its "in the road" names no terrain."""


def noun_phrase(text: str, max_words: int = 6) -> tuple[str, int]:
    """The noun phrase at the start of ``text`` and the number of characters it used."""
    phrase: list[str] = []
    used = 0
    for match in re.finditer(r"\S+", text):
        raw = match.group(0)
        word = raw.strip(".,;:!?'")
        if MASK in raw or not word:
            break
        if word in DETERMINERS and not phrase:
            used = match.end()
            continue
        if phrase and phrase[-1] in _WAY_FEATURES:
            idiom = _IN_THE_WAY.match(text, match.start())
            if idiom:
                phrase.extend(idiom.group(0).split())
                used = idiom.end()
                break
        if word in NP_STOP or word in NOT_LANDMARK_HEADS and not phrase:
            nounlike = (word in VERBS and word not in CORE_STOP) or word in ADJECTIVE_STOPS
            rest = text[match.end() :]
            trailing = (
                bool(phrase)
                and word in TRAILING_NOUNS
                and not next_is_noun(rest)
                and not (word == "turn" and _SIDE_NEXT.match(rest))
            )
            if not (nounlike and next_is_noun(rest)) and not trailing:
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


def next_is_noun(rest: str) -> bool:
    """True when the next word can continue a noun phrase ('stop' + 'sign')."""
    match = re.match(r"\s*([\w']+)", rest)
    if not match or MASK in rest[: match.end()]:
        return False
    word = match.group(1)
    return word not in NP_STOP and word not in DETERMINERS and not word.isdigit()


def valid_phrase(phrase: str) -> bool:
    if not phrase or phrase in PRONOUNS:
        return False
    words = phrase.split()
    if words[-1] in NOT_LANDMARK_HEADS or words[0] in PRONOUNS:
        return False
    return any(ch.isalpha() for ch in phrase)
