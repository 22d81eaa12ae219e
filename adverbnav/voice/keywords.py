"""The keyword channel: pocketsphinx keyphrase spotting of the safety words, in 20 ms chunks.

A stop word has to brake the car within a few hundred milliseconds, so this channel never
waits for Whisper. pocketsphinx (the en-us acoustic model and dictionary inside its wheel)
searches for each word with its own detection threshold, from the start of a speech run (the
listener hands over a short pre-roll) for ``search_s``. A spotted word only brakes when it was
said as a command: alone, the speech run short (``max_command_s``) and followed by a short
pause (``pause_for(word)``: that long with the VAD's probability under its ``quiet`` level).
Keyphrase spotting on its own fires on the first word of much ordinary talk; the pause rule
keeps sentences ("the shop on the way home") from stopping the car and costs about the
pause of latency. A pause that hisses above 3 kHz louder than the word itself is the start of
the next word ("the old stove"), not a pause. A word that passes all of that is then heard
once more by a small classifier (``voice.verifier``) that tells the safety words from words
that merely share their phones ("Joe,", "spot on,").
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from adverbnav.errors import DependencyNotInstalled

__all__ = ["DEFAULT_KEYWORDS", "KeywordSettings", "KeywordSpotter", "pause_hiss"]

DEFAULT_KEYWORDS: dict[str, float] = {"stop": 1e-35, "halt": 1e-25, "wait": 1e-28, "whoa": 1e-12}
"""Safety words and their keyphrase thresholds (lower fires more readily). "whoa" at 1e-12
finds the softly spoken ones; it then also fires first on words that begin like it
("whoever"), which its longer pause keeps from braking. "wait" at 1e-28 (1e-12 before the
verifier) finds the "wait"s of fast and clipped voices and many other stop words first; the
verifier drops most of the other words it then fires on."""


@dataclass(frozen=True)
class KeywordSettings:
    """Which words stop the car and how eagerly each is spotted."""

    keywords: dict[str, float] = field(default_factory=lambda: dict(DEFAULT_KEYWORDS))
    """Word -> pocketsphinx keyphrase threshold."""
    search_s: float = 1.2
    """How long after a speech run starts the words are searched for (s)."""
    max_command_s: float = 0.7
    """A speech run longer than this is talk, not a command (s)."""
    pause_s: float = 0.09
    """Silence after the word that confirms it was said alone (s): three 32 ms VAD windows."""
    word_pause_s: dict[str, float] = field(default_factory=lambda: {"whoa": 0.12})
    """A longer pause (four VAD windows) for a word that the start of ordinary sentences
    sounds like: the spotter hears "whoa" in "hold the ..." (s)."""

    max_pause_hiss: float | None = 7.0
    """A pause whose sound above 3 kHz is this many times the word's (``pause_hiss``) is the
    hiss of the next word's "s", not quiet: "the old stove" is no "whoa" (None: no check)."""

    max_other: float | None = 0.7
    """A spotted word whose ``StopVerifier`` probability of being some other word is this or
    more does not brake ("Joe," for "whoa"); None: no verifier."""
    verify_lead_s: float = 0.2
    """Audio before the VAD's speech start handed to the verifier: the VAD opens a run a
    little after the word's first sound (s)."""

    def pause_for(self, word: str) -> float:
        """The pause that confirms ``word`` (s)."""
        return self.word_pause_s.get(word, self.pause_s)


HISS_HZ = 3000.0
"""Where a fricative's hiss lies and a vowel's (and the car's engine) sound mostly does not."""
_FRAME = 320


def _high_band(samples: np.ndarray) -> np.ndarray:
    """RMS above ``HISS_HZ`` of each 20 ms frame of 16 kHz ``samples``."""
    n = samples.size // _FRAME
    if n == 0:
        return np.zeros(0)
    frames = samples[: n * _FRAME].reshape(n, _FRAME) * np.hanning(_FRAME)
    power = np.abs(np.fft.rfft(frames, axis=1)) ** 2
    high = np.fft.rfftfreq(_FRAME, 1.0 / 16_000) >= HISS_HZ
    return np.sqrt(power[:, high].mean(axis=1))


def pause_hiss(word: np.ndarray, pause: np.ndarray) -> float:
    """How much louder above 3 kHz the ``pause`` after a spotted word is than the ``word``'s
    median frame. A real pause is quiet or the steady noise under the word: at most 4.4 over
    the 193 stops spotted in the tuning sets, 10 dB car noise included; the "s" of "stove"
    that the VAD took for quiet after "the old" gave 11-28. The limit, 7, lies between."""
    said, after = _high_band(word), _high_band(pause)
    if said.size == 0 or after.size == 0:
        return 0.0
    return float(after.mean() / (np.median(said) + 1e-9))


def _decoder(keywords: dict[str, float]) -> Any:
    try:
        from pocketsphinx import Decoder
    except ImportError:
        raise DependencyNotInstalled("pocketsphinx", "voice") from None
    with tempfile.NamedTemporaryFile("w", suffix=".kws", delete=False) as f:
        for word, threshold in keywords.items():
            f.write(f"{word} /{threshold:g}/\n")
        path = f.name
    try:
        return Decoder(kws=path, lm=None, loglevel="FATAL")
    finally:
        os.unlink(path)


class KeywordSpotter:
    """``start(preroll)`` at a speech start, then ``feed(chunk) -> word or None`` per chunk."""

    def __init__(self, settings: KeywordSettings | None = None) -> None:
        self.settings = settings or KeywordSettings()
        self._decoder = _decoder(self.settings.keywords)
        self._active = False
        self._fed_s = 0.0

    @property
    def active(self) -> bool:
        return self._active

    def start(self, preroll: np.ndarray | None = None) -> str | None:
        """Begin a search (ending any running one); the pre-roll is searched at once."""
        self.stop()
        self._decoder.start_utt()
        self._active, self._fed_s = True, 0.0
        return self.feed(preroll) if preroll is not None and preroll.size else None

    def feed(self, chunk: np.ndarray) -> str | None:
        """Search 16 kHz float32 samples; the word spotted, or None. Ends after ``search_s``."""
        if not self._active:
            return None
        pcm = (np.clip(chunk, -1.0, 1.0) * 32767.0).astype(np.int16)
        for i in range(0, pcm.size, 320):
            self._decoder.process_raw(pcm[i : i + 320].tobytes(), False, False)
            self._fed_s += min(320, pcm.size - i) / 16_000
            hyp = self._decoder.hyp()
            if hyp is not None and hyp.hypstr.strip():
                self.stop()
                return hyp.hypstr.split()[0]
            if self._fed_s >= self.settings.search_s:
                self.stop()
                return None
        return None

    def stop(self) -> None:
        if self._active:
            self._decoder.end_utt()
            self._active = False
