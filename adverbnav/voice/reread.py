"""A second reading of what Whisper heard, against the phrases of spoken amendments.

Whisper tiny.en on a short command often returns a near miss that sounds like a phrase the
plan editor knows: "much lower" for "much slower", "the dirt log" for "the dirt road", "the
left road and the forward" for "... at the fork". ``reread`` puts such a run of words back
to the phrase it is closest to in spelling (``difflib`` ratio of the words as letters), when
it is close enough. Only words the plan editor does not know are read anew; a known word
stays as heard (Whisper's "and" for "at" aside).

It never makes the car faster or bolder than what was heard: no phrase that asks for more
speed is ever read in, so a mishearing can at worst be read as a slower request, a terrain
change (which ``check_amendment`` then checks) or nothing.
"""

from __future__ import annotations

import re
from difflib import SequenceMatcher

from adverbnav.language.cues import PLACE_HEADS, TERRAIN_HEADS, word_set

__all__ = ["PHRASES", "reread"]

PHRASES: tuple[str, ...] = (
    "slower", "much slower", "a bit slower", "slow down", "slowly", "very slowly",
    "half speed", "metres per second", "ease off",
    "asphalt road", "gravel road", "dirt road", "sandy road", "concrete path",
    "at the fork",
    "cancel that", "undo that", "scratch that", "never mind",
)  # fmt: skip
"""Phrases a near miss may be read as (none of them asks for more speed)."""

MIN_RATIO = 0.7
"""How alike (0-1, difflib ratio over the letters) a run of words must be to a phrase."""
MIN_WORD_RATIO = 0.5
"""How alike each misheard word must be to the word of the phrase it stands for."""

_LANDMARKS = word_set(
    """
    tower tent barn car statue sculpture gate tree flag sign building fence house rock post
    pole cone barrel truck van bus shed hut well
    """
)
_KEEP = (
    word_set(
        """
    a an the and at on in to of off is it go drive take stay keep get no not now please
    stop halt wait whoa faster fast quickly quicker speed up more instead then until when
    you see after before turn bit little much very slow metre meter meters
    """
    )
    | TERRAIN_HEADS
    | PLACE_HEADS
    | _LANDMARKS
    | frozenset(w for p in PHRASES for w in p.split())
)
"""Words read as said: they mean something to the plan editor already, right or wrong."""
_SAME = {("and", "at")}
"""Words Whisper hears for another word of a phrase (heard, meant)."""
_HEADS = frozenset({"road", "path"})


def _similar(a: str, b: str) -> float:
    return SequenceMatcher(None, a, b).ratio()


def _fits(gram: list[str], phrase: list[str]) -> bool:
    """Every word is the phrase's word, a known stand-in for it, or an unknown word like it;
    an unknown word after a terrain word that matched stands for the phrase's road or path."""
    unknown = 0
    for k, (heard, meant) in enumerate(zip(gram, phrase, strict=True)):
        if heard == meant or (heard, meant) in _SAME:
            continue
        if heard in _KEEP:
            return False
        unknown += 1
        after_terrain = k > 0 and gram[k - 1] == phrase[k - 1] and meant in _HEADS
        if not after_terrain and _similar(heard, meant) < MIN_WORD_RATIO:
            return False
    return unknown > 0


def reread(text: str) -> str:
    """``text`` with each near-miss run of words replaced by the phrase it sounds like."""
    words = re.sub(r"[^\w' ]+", " ", text.lower()).split()
    candidates: list[tuple[float, int, int, str]] = []
    for phrase in PHRASES:
        meant = phrase.split()
        for i in range(len(words) - len(meant) + 1):
            gram = words[i : i + len(meant)]
            if _fits(gram, meant):
                said = [m if (h, m) in _SAME else h for h, m in zip(gram, meant, strict=True)]
                ratio = _similar(" ".join(said), phrase)
                if ratio >= MIN_RATIO:
                    candidates.append((ratio, i, len(meant), phrase))
    if not candidates:
        return text
    out: list[str] = list(words)
    taken = [False] * len(words)
    for _, i, n, phrase in sorted(candidates, key=lambda c: (-c[0], c[1])):
        if not any(taken[i : i + n]):
            taken[i : i + n] = [True] * n
            out[i : i + n] = [phrase] + [""] * (n - 1)
    return " ".join(w for w in out if w)
