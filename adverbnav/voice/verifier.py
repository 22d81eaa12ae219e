"""A second look at a spotted safety word before it brakes: is this word "stop", or "Joe,"?

pocketsphinx's keyphrase search compares the word's phones with a free phone loop, so a short
word that shares most of them ("Joe," for "whoa", "spot on," for "stop") can pass it and its
pause rule. The verifier is a small classifier over the word's log-mel spectrum, resampled to
a fixed number of frames so speaking rate matters less, with the mean of each band removed so
gain and a steady noise floor matter less. It tells the four safety words from other words;
a spotted word brakes only when the verifier does not find it to be some other word.

It was trained on espeak-ng speech of voices that no measurement set uses, in the car's noise
and in pink noise (``scripts/train_stop_verifier.py``, which also writes the weights here).
Two such classifiers, trained on different draws, vote (their probabilities are averaged).
Inference is numpy only: one 40 x 24 spectrum and a few matrix products, about a millisecond
on the keyword channel.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from adverbnav.errors import ConfigError
from adverbnav.language.speech import SAMPLE_RATE

__all__ = ["CLASSES", "StopVerifier", "features", "load_verifier"]

CLASSES = ("stop", "halt", "wait", "whoa", "other")
"""What the verifier tells apart: the safety words and everything else."""
N_MELS = 40
N_FRAMES = 24
_WIN, _HOP = 400, 160  # 25 ms windows every 10 ms
WEIGHTS = Path(__file__).with_name("stop_verifier.npz")


@lru_cache(maxsize=1)
def _mel_bank() -> np.ndarray:
    """Triangular mel filters from 100 Hz to 7.6 kHz over a 512-point spectrum."""
    n_fft = 512

    def mel(hz: np.ndarray | float) -> np.ndarray:
        return 2595.0 * np.log10(1.0 + np.asarray(hz) / 700.0)

    edges_mel = np.linspace(mel(100.0), mel(7600.0), N_MELS + 2)
    edges_hz = 700.0 * (10 ** (edges_mel / 2595.0) - 1.0)
    bins = np.fft.rfftfreq(n_fft, 1.0 / SAMPLE_RATE)
    bank = np.zeros((N_MELS, bins.size))
    for i in range(N_MELS):
        lo, mid, hi = edges_hz[i : i + 3]
        rise = (bins - lo) / (mid - lo)
        fall = (hi - bins) / (hi - mid)
        bank[i] = np.clip(np.minimum(rise, fall), 0.0, None)
    return bank


def features(word: np.ndarray) -> np.ndarray:
    """The verifier's input for 16 kHz float32 ``word`` audio (speech start to speech end):
    a ``N_MELS * N_FRAMES`` log-mel spectrum with each band's mean removed, then its length."""
    samples = np.asarray(word, np.float64).reshape(-1)
    if samples.size < _WIN:
        samples = np.pad(samples, (0, _WIN - samples.size))
    n = 1 + (samples.size - _WIN) // _HOP
    index = np.arange(_WIN)[None, :] + _HOP * np.arange(n)[:, None]
    frames = samples[index] * np.hamming(_WIN)
    power = np.abs(np.fft.rfft(frames, n=512, axis=1)) ** 2
    logmel = np.log(power @ _mel_bank().T + 1e-10)
    positions = np.linspace(0.0, n - 1.0, N_FRAMES)
    grid = np.stack([np.interp(positions, np.arange(n), band) for band in logmel.T])
    grid -= grid.mean(axis=1, keepdims=True)
    duration = samples.size / SAMPLE_RATE
    return np.concatenate([grid.reshape(-1), [duration]]).astype(np.float32)


@dataclass(frozen=True)
class StopVerifier:
    """A few two-layer classifiers over ``features`` (each array's first axis is the member);
    their probabilities are averaged."""

    mean: np.ndarray
    scale: np.ndarray
    w1: np.ndarray
    b1: np.ndarray
    w2: np.ndarray
    b2: np.ndarray

    def classify(self, x: np.ndarray) -> np.ndarray:
        """The probability of each of ``CLASSES`` for each row of ``features`` in ``x``."""
        z = (np.asarray(x)[None, :, :] - self.mean[:, None, :]) / self.scale[:, None, :]
        hidden = np.maximum(np.einsum("mni,mih->mnh", z, self.w1) + self.b1[:, None, :], 0.0)
        logits = np.einsum("mnh,mhc->mnc", hidden, self.w2) + self.b2[:, None, :]
        p = np.exp(logits - logits.max(axis=2, keepdims=True))
        return (p / p.sum(axis=2, keepdims=True)).mean(axis=0)

    def probabilities(self, word: np.ndarray) -> np.ndarray:
        """The probability of each of ``CLASSES`` for the ``word`` audio."""
        return self.classify(features(word)[None, :])[0]

    def other_probability(self, word: np.ndarray) -> float:
        """How sure the verifier is that ``word`` is no safety word at all."""
        return float(self.probabilities(word)[CLASSES.index("other")])


@lru_cache(maxsize=4)
def load_verifier(path: Path | str = WEIGHTS) -> StopVerifier:
    """The verifier saved at ``path`` (by ``scripts/train_stop_verifier.py``)."""
    path = Path(path)
    try:
        saved = np.load(path)
    except (OSError, ValueError) as exc:
        raise ConfigError(
            f"The stop-word verifier's weights '{path}' cannot be read ({exc}); reinstall "
            "adverbnav or run scripts/train_stop_verifier.py to write them again."
        ) from None
    with saved:
        return StopVerifier(
            **{k: saved[k].astype(np.float32) for k in ("mean", "scale", "w1", "b1", "w2", "b2")}
        )
