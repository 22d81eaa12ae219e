"""What landmark words say about the object's shape: its typical height, and whether its body
reaches the ground or stands on a thin support.

The landmark detector (:mod:`adverbnav.perception.landmarks`) places a blob that shows no ground
contact by its top edge and the object's typical height, and asks a blob so placed to reach
down towards the ground unless the object stands on a pole, legs or a trunk.
"""

from __future__ import annotations

__all__ = ["ON_THIN_SUPPORT", "TYPICAL_HEIGHTS_M", "reaches_ground", "typical_height_m"]

TYPICAL_HEIGHTS_M: dict[str, float] = {
    "fallen tree": 0.6, "tree trunk": 0.6, "log": 0.6, "trunk": 0.6,
    "car": 1.5, "vehicle": 1.5, "automobile": 1.5, "sedan": 1.5, "van": 2.0, "truck": 3.0,
    "bus": 3.2, "tractor": 2.5, "sculpture": 2.0, "statue": 2.0, "figure": 2.0, "barn": 7.0,
    "shed": 2.5, "hut": 2.5, "house": 7.0, "building": 8.0, "tower": 12.0, "sign": 2.2,
    "board": 2.2, "cone": 0.7, "pylon": 0.7, "tree": 6.0, "tent": 1.5, "pole": 3.0,
    "post": 1.2, "fence": 1.2, "gate": 1.5, "person": 1.7, "bench": 0.9, "mailbox": 1.2,
    "hydrant": 0.8, "lamp": 4.0, "boulder": 1.0, "rock": 0.8, "bush": 1.2,
}  # fmt: skip
"""Typical real-world height (m) of common landmark words; the longest match in a phrase wins
(``fallen tree`` before ``tree``), then its last known word (the head noun)."""


ON_THIN_SUPPORT = frozenset({"sign", "board", "tower", "lamp", "pole", "tree", "mailbox"})
"""Words of :data:`TYPICAL_HEIGHTS_M` for objects whose body stands on a pole, legs or a trunk
that a coarse segmentation misses, so their blob may end well above the ground."""


def _object_word(phrase: str) -> str | None:
    """The key of :data:`TYPICAL_HEIGHTS_M` a phrase names (see there), or None."""
    words = phrase.lower().replace("-", " ").split()
    for n in range(len(words), 0, -1):
        for start in range(len(words) - n, -1, -1):
            key = " ".join(words[start : start + n])
            if key in TYPICAL_HEIGHTS_M:
                return key
    return None


def typical_height_m(phrase: str) -> float | None:
    """Typical height (m) of the object a landmark phrase names, or None for unknown words."""
    key = _object_word(phrase)
    return None if key is None else TYPICAL_HEIGHTS_M[key]


def reaches_ground(phrase: str) -> bool:
    """Whether the object a landmark phrase names shows its body down to the ground (a car, a
    barn, a fallen tree), not on a thin support (a sign, a water tower, a standing tree);
    True for unknown words."""
    return _object_word(phrase) not in ON_THIN_SUPPORT
