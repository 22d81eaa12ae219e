"""The look-alike check: is a landmark's blob the landmark, or another object the segmenter knows?

A blob can be another object the segmenter takes for the landmark (a blue tent for a parked
car: asked only for ``parked car``, the tent's pixels have nothing better to go to). The check
asks the segmenter once more, with the landmark beside the other objects it knows
(:data:`LOOKALIKES`), and gives the share of the blob on which the landmark out-scores them.
It also gives the part of the blob the landmark wins against them and the sky (its own
extent): the navigator's queries have no sky, so a tank on legs takes the sky about it up to
the frame's top edge, and then its top edge says nothing about its distance.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import cv2
import numpy as np

if TYPE_CHECKING:
    from adverbnav.perception.segmenter import Segmenter
    from adverbnav.perception.text_encoder import TextEncoder

__all__ = [
    "LOOKALIKES", "NAMING_SIMILARITY", "SKY", "TALL_GROUND", "LookalikeCheck", "Verdict", "named_object",
]  # fmt: skip

LOOKALIKES: tuple[str, ...] = (
    "parked car", "animal sculpture", "red barn", "water tower", "stop sign", "orange cone",
    "fallen tree", "blue tent", "rock", "barrier", "tree", "bush",
)  # fmt: skip
"""The upright objects ``lseg-mini`` was trained to name (its training table's canonical
names): the rivals a landmark's blob must beat to count (see :class:`LookalikeCheck`)."""

TALL_GROUND: tuple[str, ...] = ("tall grass",)
"""Ground that stands up like an object: also a rival, since tall grass and a bush beside it
were the blobs most often taken for a fallen tree on the false-trigger drives."""

SKY = "sky"
"""The query the landmark's own extent must also beat (see :class:`Verdict`)."""

NAMING_SIMILARITY = 0.4
"""Least MiniLM cosine at which an unknown landmark phrase is taken to name its nearest
known object ("sedan" -> parked car 0.49); below it the phrase names none of them."""


def named_object(
    phrase: str, objects: Sequence[str] = LOOKALIKES, encoder: TextEncoder | None = None
) -> str | None:
    """The known object a landmark phrase names, or None.

    A phrase from the training table names its class ("tree trunk" -> fallen tree, where MiniLM
    would say tree), also after the lexicon's rewrites ("motorcar" -> car -> parked car); any
    other phrase names its nearest object by MiniLM cosine when that reaches
    :data:`NAMING_SIMILARITY`. ``encoder`` (loaded when needed) embeds the phrases.
    """
    from adverbnav.perception.synonyms import expansions, training_names

    text = " ".join(phrase.lower().split())
    for candidate in (text, *expansions(text)):
        for name in objects:
            if candidate in training_names(name):
                return name
    if not objects:
        return None
    if encoder is None:
        from adverbnav.perception.text_encoder import TextEncoder

        encoder = TextEncoder()
    vectors = encoder.encode([text, *objects])
    similarity = vectors[1:] @ vectors[0]
    best = int(np.argmax(similarity))
    return objects[best] if similarity[best] >= NAMING_SIMILARITY else None


@dataclass(frozen=True)
class Verdict:
    """What :class:`LookalikeCheck` finds in one blob."""

    lead: float
    """Share of the blob's pixels on which the landmark out-scores every rival object."""
    own: np.ndarray | None = None
    """The blob's pixels (on the blob's grid) on which the landmark out-scores every rival and
    the sky; None when it wins none."""


class LookalikeCheck:
    """Asks a segmenter whether a landmark's blob is the landmark or another known object.

    ``check(image, blob) -> Verdict``: the share of the blob's pixels on which the landmark
    scores above every rival, the known objects (:data:`LOOKALIKES`) other than the one the
    phrase names (:func:`named_object`), segmented together with the sky at half the frame's
    size (the landmark's own cells are coarser), and the pixels where it beats the sky too. A
    softmax segmenter compares two queries the same whatever else is asked, so this equals
    asking everything at once, at the cost of one more segmenter call on the frames where a
    blob would count. No rival leaves the lead at 1.
    ``encoder`` defaults to the segmenter's ``text_encoder`` where it has one.
    """

    def __init__(
        self,
        segmenter: Segmenter,
        landmark: str,
        objects: Sequence[str] = LOOKALIKES,
        encoder: TextEncoder | None = None,
    ) -> None:
        encoder = encoder or getattr(segmenter, "text_encoder", None)
        own = named_object(landmark, objects, encoder)
        self.segmenter = segmenter
        self.landmark = landmark
        self.rivals = [o for o in (*objects, *TALL_GROUND) if o != own and o != landmark]

    def __call__(self, image: np.ndarray, blob: np.ndarray) -> Verdict:
        image = np.asarray(image)
        height, width = image.shape[:2]
        size = (max(1, width // 2), max(1, height // 2))
        small = cv2.resize(image, size, interpolation=cv2.INTER_AREA)
        scores = self.segmenter.segment(small, [self.landmark, *self.rivals, SKY])
        mine, rivals, sky = scores[0], scores[1:-1], scores[-1]
        beats_rivals = mine > rivals.max(axis=0) if self.rivals else np.ones(mine.shape, bool)
        grid = (scores.shape[2], scores.shape[1])
        inside = cv2.resize(blob.astype(np.uint8), grid, interpolation=cv2.INTER_NEAREST) > 0
        if not inside.any():
            return Verdict(1.0, None)
        lead = float(beats_rivals[inside].mean())
        wins = (beats_rivals & (mine > sky)).astype(np.uint8)
        back = (blob.shape[1], blob.shape[0])
        own = blob & (cv2.resize(wins, back, interpolation=cv2.INTER_NEAREST) > 0)
        return Verdict(lead, own if own.any() else None)
