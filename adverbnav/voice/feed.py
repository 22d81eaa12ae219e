"""Audio for the listener in a simulation: clips said at given times over the car's own noise.

``--say T:FILE`` puts the clip FILE into the stream at simulated time T, as a microphone would
have heard it; ``chunk(t0, t1)`` returns the stream's samples between two times, so the run
loop hands the listener real-time-sized chunks (20 ms) as simulated time advances. Under the
clips lies the car's engine and wind noise at RMS ``noise_rms`` (seeded), or silence when it
is None.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from adverbnav.errors import AudioError
from adverbnav.language.speech import SAMPLE_RATE, load_audio
from adverbnav.voice.noise import car_noise

__all__ = ["CHUNK_S", "AudioSchedule", "SaidClip", "parse_say", "speech_end"]

CHUNK_S = 0.02
"""Length of one chunk handed to the listener (s): what a microphone driver delivers."""


@dataclass(frozen=True)
class SaidClip:
    """One clip said at simulated time ``t`` (s)."""

    t: float
    path: Path
    samples: np.ndarray
    speech_end_s: float | None = None
    """Where the speech ends in the clip (s), for latencies measured from the end of a word."""


def speech_end(samples: np.ndarray) -> float:
    """Time of the last sample louder than 2 % of the clip's 10 ms envelope peak (s)."""
    env = np.convolve(np.abs(samples), np.ones(160) / 160, mode="same")
    loud = np.flatnonzero(env > 0.02 * float(env.max())) if env.size else np.zeros(0, int)
    return float(loud[-1]) / SAMPLE_RATE if loud.size else 0.0


def parse_say(spec: str) -> SaidClip:
    """Read a ``T:FILE`` option: T in seconds of simulated time, FILE an audio file."""
    head, sep, tail = spec.partition(":")
    try:
        t = float(head)
    except ValueError:
        t = -1.0
    if not sep or not tail or not t >= 0.0 or not np.isfinite(t):
        raise AudioError(
            f"--say '{spec}' is not TIME:FILE; give the simulated time in seconds and an audio "
            "file, e.g. --say 12.5:stop.wav."
        )
    samples = load_audio(tail)
    return SaidClip(t, Path(tail), samples, speech_end(samples))


class AudioSchedule:
    """The simulated microphone: clips at their times, over seeded car noise."""

    def __init__(
        self, clips: list[SaidClip], seed: int = 0, noise_rms: float | None = 0.01
    ) -> None:
        self.clips = sorted(clips, key=lambda c: c.t)
        self._rng = np.random.default_rng(seed)
        self._noise_gain = noise_rms
        self._block = np.zeros(0, np.float32)
        self._block_start = 0

    def chunk(self, t0: float, t1: float, speed_mps: float = 2.0) -> np.ndarray:
        """Samples of the stream in [t0, t1) (s)."""
        i0, i1 = int(round(t0 * SAMPLE_RATE)), int(round(t1 * SAMPLE_RATE))
        out = np.zeros(max(i1 - i0, 0), np.float32)
        for clip in self.clips:
            c0 = int(round(clip.t * SAMPLE_RATE))
            a, b = max(i0, c0), min(i1, c0 + clip.samples.size)
            if a < b:
                out[a - i0 : b - i0] += clip.samples[a - c0 : b - c0]
        if self._noise_gain is not None and out.size:
            out += self._noise(i0, out.size, speed_mps)
        return np.clip(out, -1.0, 1.0)

    def _noise(self, i0: int, n: int, speed_mps: float) -> np.ndarray:
        """Car noise, generated a second at a time so consecutive chunks join up."""
        need_end = i0 + n
        while self._block_start + self._block.size < need_end:
            fresh = car_noise(SAMPLE_RATE, self._rng, speed_mps) * self._noise_gain
            keep = self._block[max(i0 - self._block_start, 0) :]
            self._block_start = self._block_start + self._block.size - keep.size
            self._block = np.concatenate([keep, fresh])
        a = i0 - self._block_start
        return self._block[max(a, 0) : max(a, 0) + n]

    def end_s(self) -> float:
        """When the last clip is over (s)."""
        return max((c.t + c.samples.size / SAMPLE_RATE for c in self.clips), default=0.0)
