"""A closer hearing of the answer to a question: is a misheard short answer a yes?

A bolder change is asked back ("Speed 3.5 m/s? Say yes to confirm.") and applied only on a yes.
Whisper tiny.en mishears short answers more than anything else ("Connect." for "correct",
"Show up." for "sure", "Next slide." for "that's right"), and a yes it mishears leaves the
change unapplied. When a question waits and the reading of the next speech run is no yes,
``sounds_like_yes`` scores the run's audio against short yes phrases and short no phrases
(``WhisperTranscriber.log_probs``: Whisper's decoder forced through each phrase) and takes it
as a yes only when all of these hold:

- the reading has no word of refusal or of safety in it ("Yes, not right." stays no yes) and
  at most ``max_words`` words (answers are short);
- the best yes phrase reaches ``floor`` (the audio fits it at all) and out-scores the best no
  phrase by ``margin`` nats.

The listener asks only when its editor would not act on the reading itself (a new change of
plan in answer to the question stays that change). It never makes a no a yes by itself: a
refusal the decoder hears as a yes phrase is already a yes by its reading (espeak-ng's "nah"
is read as "Yeah."), and this check only adds yeses to readings that said neither.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from adverbnav.language.cues import word_set

if TYPE_CHECKING:
    from adverbnav.language.speech import WhisperTranscriber

__all__ = ["NO_PHRASES", "REFUSAL_WORDS", "YES_PHRASES", "AnswerSettings", "sounds_like_yes"]

YES_PHRASES: tuple[str, ...] = (
    "Yes.", "Yeah.", "Yep.", "Correct.", "Sure.", "That's right.", "That's it.", "Exactly.",
    "Aye.", "Absolutely.",
)  # fmt: skip
"""Short ways to say yes, each scored against the audio."""
NO_PHRASES: tuple[str, ...] = (
    "No.", "Nope.", "Nah.", "Not that.", "Negative.", "Don't.", "Wrong.", "Cancel.",
    "Never mind.", "Stop.", "Wait.",
)  # fmt: skip
"""Short ways to say no (and safety words), the rivals a yes must beat."""
REFUSAL_WORDS = word_set(
    """
    no not nope nah don't dont never wrong negative cancel stop halt wait whoa undo scratch
    """
)
"""Words of a reading that is never taken as a yes, whatever the audio scores."""


@dataclass(frozen=True)
class AnswerSettings:
    """When a misheard answer counts as a yes (``ListenerSettings.answers``)."""

    margin: float = 6.0
    """Nats by which the best yes phrase must out-score the best no phrase. On the answers of
    the tuned sets (107 yes, 36 no) a refusal came within 5.9 of a yes ("negative")."""
    floor: float = -6.0
    """Least log-probability of the best yes phrase: below it the audio is no short yes."""
    max_words: int = 5
    """Longest reading that may be an answer (words)."""


def may_be_answer(said: str, settings: AnswerSettings) -> bool:
    """Whether a reading (as ``grammar.words`` gives it) is short and refuses nothing."""
    heard = said.split()
    return 0 < len(heard) <= settings.max_words and not REFUSAL_WORDS & set(heard)


def sounds_like_yes(
    transcriber: WhisperTranscriber,
    samples: np.ndarray,
    said: str,
    settings: AnswerSettings | None = None,
) -> bool:
    """True when the speech run ``samples``, read as ``said``, is a yes by its sound."""
    settings = settings or AnswerSettings()
    if not may_be_answer(said, settings):
        return False
    scores = transcriber.log_probs(samples, (*YES_PHRASES, *NO_PHRASES))
    best_yes = max(scores[: len(YES_PHRASES)])
    best_no = max(scores[len(YES_PHRASES) :])
    return best_yes >= settings.floor and best_yes - best_no >= settings.margin
