"""Synthetic noise beneath speech: the car's own engine and wind, and broadband noise.

Every generator takes its own seeded ``numpy.random.Generator`` and returns float32 samples at
16 kHz, so a clip mixed with noise is the same on every run. ``mix_at_snr`` scales noise so the
speech-to-noise power ratio over the speech part is the one asked for.
"""

from __future__ import annotations

import numpy as np

from adverbnav.language.speech import SAMPLE_RATE

__all__ = ["car_noise", "engine_noise", "mix_at_snr", "pink_noise", "wind_noise"]


def pink_noise(n: int, rng: np.random.Generator) -> np.ndarray:
    """1/f noise of unit RMS, by shaping white noise in the frequency domain."""
    spectrum = np.fft.rfft(rng.standard_normal(n))
    freqs = np.fft.rfftfreq(n)
    freqs[0] = freqs[1] if n > 1 else 1.0
    pink = np.fft.irfft(spectrum / np.sqrt(freqs), n)
    return (pink / (np.std(pink) + 1e-12)).astype(np.float32)


def engine_noise(n: int, rng: np.random.Generator, speed_mps: float = 2.0) -> np.ndarray:
    """An electric drive's whine and gear rumble: harmonics of a speed-dependent fundamental.

    The fundamental (Hz) rises with speed; its harmonics fall off as 1/k, and a slow random
    wobble of the pitch and of the amplitude keeps it from being a pure chord.
    """
    t = np.arange(n) / SAMPLE_RATE
    base = 40.0 + 25.0 * max(speed_mps, 0.0)
    wobble = 1.0 + 0.02 * np.sin(2 * np.pi * 0.7 * t + rng.uniform(0, 2 * np.pi))
    phase = 2 * np.pi * np.cumsum(base * wobble) / SAMPLE_RATE
    tone = sum(np.sin(k * phase + rng.uniform(0, 2 * np.pi)) / k for k in range(1, 9))
    rumble = np.convolve(rng.standard_normal(n), np.ones(64) / 64, mode="same") * 4.0
    am = 1.0 + 0.2 * np.sin(2 * np.pi * 3.0 * t + rng.uniform(0, 2 * np.pi))
    out = (tone + rumble) * am
    return (out / (np.std(out) + 1e-12)).astype(np.float32)


def wind_noise(n: int, rng: np.random.Generator) -> np.ndarray:
    """Low-passed noise with slow gusts: what the wind does to a microphone on a moving car."""
    low = np.convolve(rng.standard_normal(n), np.ones(24) / 24, mode="same")
    t = np.arange(n) / SAMPLE_RATE
    gust = 0.6 + 0.4 * np.sin(2 * np.pi * 0.3 * t + rng.uniform(0, 2 * np.pi)) ** 2
    out = low * gust
    return (out / (np.std(out) + 1e-12)).astype(np.float32)


def car_noise(n: int, rng: np.random.Generator, speed_mps: float = 2.0) -> np.ndarray:
    """Engine and wind together (equal power), unit RMS."""
    out = engine_noise(n, rng, speed_mps) + wind_noise(n, rng)
    return (out / (np.std(out) + 1e-12)).astype(np.float32)


def mix_at_snr(speech: np.ndarray, noise: np.ndarray, snr_db: float) -> np.ndarray:
    """Speech plus noise scaled to ``snr_db`` over the speech's loud part; clipped to [-1, 1].

    The speech power is taken over samples above 1 % of its peak, so leading and trailing
    silence does not make the noise quieter than the ratio says.
    """
    speech = np.asarray(speech, dtype=np.float32)
    noise = np.resize(np.asarray(noise, dtype=np.float32), speech.shape)
    peak = float(np.max(np.abs(speech))) if speech.size else 0.0
    loud = speech[np.abs(speech) > 0.01 * peak] if peak > 0 else speech
    p_speech = float(np.mean(np.square(loud, dtype=np.float64))) if loud.size else 0.0
    p_noise = float(np.mean(np.square(noise, dtype=np.float64))) or 1.0
    gain = np.sqrt(p_speech / (p_noise * 10.0 ** (snr_db / 10.0)))
    return np.clip(speech + gain * noise, -1.0, 1.0).astype(np.float32)
