"""Parse-guided re-decoding: a first reading the plan editor cannot use is decoded again.

Whisper tiny.en mishears short commands, most of all under the car's noise ("Could you drop
the steep little?" for "could you drop the speed a little"). When the first (greedy)
transcript of a speech run names nothing the editor can act on (no speed, terrain or
landmark; a terrain no world knows; an unclear landmark), the same audio is decoded again,
and a change of plan that several of the new hypotheses agree on is taken:

    first reading --PlanEditor: rejected for what it heard?--> READINGS in turn: the 5 best
    of a beam search with the amendment prompt, then without a prompt (one encoding of the
    audio for both) --> ``choose``: the change of plan at least ``agree`` (2) hypotheses
    give (alternatives of at most 9 words) --> PlanEditor.amend (the real one) with that text

What keeps it safe:

- Only a first reading rejected for its *hearing* is decoded again (``worth_redecoding``): a
  reading that asks for no more speed, contradicts itself or was applied never is.
- An alternative must be a change of plan (speed, terrain, landmark, new instruction,
  cancel; ``acceptable``): never a resume, a stop or a "yes". The first reading already
  dropped any question waiting for a yes, so no alternative can confirm a bolder change.
- An alternative goes through the same ``PlanEditor.amend`` as any reading: a change that
  would make the car faster or prefer what it avoids is asked back ("... ? Say yes.").
- Two hypotheses must agree on the change, in a text of at most 9 words: a lone hypothesis
  of ten finds an amendment in chatter ("The dirt climbed onto the rock edge." for "The goat
  climbed onto the rocky ledge"), and so do two of a long sentence.

Only failed first readings pay the extra decodes (``benchmarks/voice_redecode.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from adverbnav.errors import AdverbnavError
from adverbnav.language.speech import WhisperTranscriber
from adverbnav.voice.amend import Amendment, PlanEditor
from adverbnav.voice.reread import reread

__all__ = [
    "OTHER_PROMPT",
    "READINGS",
    "Reading",
    "RedecodeSettings",
    "acceptable",
    "choose",
    "denoise",
    "louder",
    "readings_of",
    "redecode",
    "worth_redecoding",
]

OTHER_PROMPT = (
    "Could you slow down a little, ease off, not so fast, drop the speed, one metre per second. "
    "Get onto the dirt road, keep off the grass, stay on the gravel road. Pull over at the "
    "yellow tent, when the road forks take the left one. Start over: follow the sandy road. "
    "Take that back."
)
"""Another prompt of amendment phrases (how other people say them), for a second reading."""

_HEARING = (
    "names no speed, terrain or landmark",
    "is no terrain the robot knows",
    "not clear what to do at the landmark",
    "no speed was heard",
    "is not something the robot can see",
    "nothing was heard",
)
"""Reasons of a rejection that come from what was heard, not from what was meant."""
_EDITS = frozenset({"speed", "terrain", "landmark", "instruction", "cancel"})


@dataclass(frozen=True)
class Reading:
    """One other way to decode a speech run."""

    name: str
    prompt: str | None = None
    """Initial prompt; None: the plan channel's own; "": none."""
    n: int = 5
    """Hypotheses of one beam search of this width; 1: greedy, as the first reading."""
    audio: str = "as heard"
    """'as heard', 'denoised' (``denoise``) or 'louder' (``louder``)."""


READINGS: tuple[Reading, ...] = (
    Reading("n best, amendment prompt"),
    Reading("n best, no prompt", prompt=""),
)
"""The readings the listener tries, in turn, after a failed first one."""


def worth_redecoding(amendment: Amendment) -> bool:
    """True when the editor rejected a reading for what it heard (not for what it meant)."""
    return (
        not amendment.applied
        and amendment.proposal is None
        and amendment.reason is not None
        and any(h in amendment.reason for h in _HEARING)
    )


def acceptable(amendment: Amendment) -> bool:
    """True when an alternative reading is a change of plan the editor applies or asks back."""
    return amendment.kind in _EDITS and (amendment.applied or amendment.proposal is not None)


def denoise(
    samples: np.ndarray, frame: int = 512, over: float = 1.5, floor: float = 0.05
) -> np.ndarray:
    """Stationary-noise reduction by spectral subtraction: the noise power per frequency is
    the mean of the quietest fifth of the frames (the pre-roll, the gaps between words);
    ``over`` times it is taken off each frame's power, no bin below ``floor`` of its level."""
    x = np.asarray(samples, np.float32).reshape(-1)
    hop = frame // 2
    n = 1 + (x.size - frame) // hop if x.size >= 2 * frame else 0
    if n < 5:
        return x
    window = np.hanning(frame + 1)[:frame].astype(np.float32)
    frames = np.lib.stride_tricks.sliding_window_view(x, frame)[::hop][:n] * window
    spectrum = np.fft.rfft(frames, axis=1)
    power = np.abs(spectrum) ** 2
    quiet = np.argsort(power.sum(axis=1))[: max(1, n // 5)]
    noise = power[quiet].mean(axis=0)
    gain = np.sqrt(np.maximum(1.0 - over * noise / np.maximum(power, 1e-12), floor**2))
    out = np.fft.irfft(spectrum * gain, n=frame, axis=1) * window
    y = np.zeros(x.size, np.float64)
    norm = np.zeros(x.size, np.float64)
    for i in range(n):
        y[i * hop : i * hop + frame] += out[i]
        norm[i * hop : i * hop + frame] += window**2
    covered = norm > 1e-3
    y[covered] /= norm[covered]
    y[~covered] = x[~covered]
    return y.astype(np.float32)


def louder(samples: np.ndarray, peak: float = 0.5, max_gain: float = 30.0) -> np.ndarray:
    """The run scaled so that its 99.9th percentile of amplitude is ``peak``."""
    x = np.asarray(samples, np.float32).reshape(-1)
    level = float(np.percentile(np.abs(x), 99.9)) if x.size else 0.0
    gain = min(peak / level, max_gain) if level > 0 else 1.0
    return np.clip(x * gain, -1.0, 1.0).astype(np.float32)


def readings_of(
    transcriber: WhisperTranscriber, samples: np.ndarray, reading: Reading
) -> list[str]:
    """The texts one reading gives for a speech run, best first."""
    audio = {"denoised": denoise, "louder": louder}.get(reading.audio, lambda s: s)(samples)
    if reading.n == 1:
        options = {} if reading.prompt is None else {"initial_prompt": reading.prompt or None}
        try:
            return [transcriber.transcribe(audio, "heard while driving", options).text]
        except AdverbnavError:  # no speech in this reading: nothing to offer
            return []
    return transcriber.hypotheses(audio, reading.n, reading.prompt)


@dataclass(frozen=True)
class RedecodeSettings:
    """How a failed first reading is decoded again (``ListenerSettings.redecode``)."""

    readings: tuple[Reading, ...] = READINGS
    """The other readings, in turn; a later one is decoded only when the earlier ones give
    no change that enough hypotheses agree on."""
    agree: int = 2
    """How many hypotheses (of all the readings decoded so far) must give the same change
    before it is taken: one lone hypothesis of a beam search finds an amendment in chatter."""
    start_within_s: float = 1.0
    """Decode again only when the first reading was done this soon after the run was handed
    over (s): the other readings take about 1.0-1.3 s more on 2 cores, and a change must come
    within 2.5 s of the end of speech. A loaded machine skips them and keeps that bound."""
    max_words: int = 9
    """Longest alternative taken (words): the readings are for short commands; in a sentence
    of ten words or more the hypotheses find a terrain word too easily ("The top on the field
    in the lovely new moment of valley.")."""


def choose(
    texts: list[str], editor: PlanEditor, agree: int = 2, max_words: int | None = 9
) -> str | None:
    """Of alternative ``texts`` (best first), the first one whose change of plan at least
    ``agree`` of them give, the change most of them give winning; None when there is none.
    A text of more than ``max_words`` words is no candidate. Each text is tried on a copy of
    ``editor``; the real one is left as it is."""
    votes: dict[tuple, list] = {}
    for text in texts:
        if not text.strip() or (max_words is not None and len(text.split()) > max_words):
            continue
        amendment = editor.try_amend(reread(text))
        if not acceptable(amendment):
            continue
        plan = amendment.proposal or amendment.plan
        key = (amendment.kind, amendment.leg_index, plan.model_dump_json())
        votes.setdefault(key, [0, text])[0] += 1
    best = max(votes.values(), key=lambda v: v[0], default=None)  # first of the most voted
    return best[1] if best is not None and best[0] >= agree else None


def redecode(
    transcriber: WhisperTranscriber,
    samples: np.ndarray,
    editor: PlanEditor,
    settings: RedecodeSettings | None = None,
) -> str | None:
    """The alternative text of ``samples`` to act on (``choose``), or None: the readings are
    decoded in turn until one gives a change enough hypotheses agree on."""
    settings = settings or RedecodeSettings()
    texts: list[str] = []
    for reading in settings.readings:
        texts += readings_of(transcriber, samples, reading)
        chosen = choose(texts, editor, settings.agree, settings.max_words)
        if chosen is not None:
            return chosen
    return None
