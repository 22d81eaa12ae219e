"""Audio input for speech recognition: a file or samples -> 16 kHz mono float32, checked.

Sizes, durations, sample rates and channel counts are bounded before anything is decoded, so
a broken or hostile file is one sentence, never a hang or a traceback.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from adverbnav.errors import AudioError

__all__ = [
    "MAX_DURATION_S",
    "MAX_FILE_BYTES",
    "MIN_DURATION_S",
    "RATE_RANGE_HZ",
    "SAMPLE_RATE",
    "check_samples",
    "load_audio",
]

SAMPLE_RATE = 16_000
"""Whisper's input rate (Hz); every input is resampled to it."""
MIN_DURATION_S = 0.3
"""Shorter audio is refused: no instruction fits in it (s)."""
MAX_DURATION_S = 600.0
"""Longer audio is refused before it is decoded: an instruction is seconds, not hours (s)."""
MAX_FILE_BYTES = 64 << 20
"""Larger audio files are refused before they are decoded (bytes)."""
RATE_RANGE_HZ = (1_000, 384_000)
"""Sample rates a header may give (Hz); anything else is a broken or hostile header."""
_MAX_CHANNELS = 32
_SILENCE_PEAK = 1e-3
"""Audio whose absolute peak stays below this (full scale = 1) is taken as silence."""
_FORMATS = "WAV, FLAC, MP3 or OGG"


def _to_mono_16k(samples: np.ndarray, rate: int) -> np.ndarray:
    if samples.ndim == 2:
        samples = samples.mean(axis=1)
    samples = samples.astype(np.float32, copy=False)
    if rate != SAMPLE_RATE and samples.size:
        from scipy.signal import resample_poly

        g = int(np.gcd(int(rate), SAMPLE_RATE))
        samples = resample_poly(samples, SAMPLE_RATE // g, int(rate) // g).astype(np.float32)
    return samples


_SNDFILE_SUFFIXES = {".wav", ".wave", ".flac", ".ogg", ".oga", ".aif", ".aiff", ".au"}


def _check_header(path: Path, rate: int, channels: int, frames: int) -> None:
    """Refuse a header whose rate, channels or length would make no sense or no sane array."""
    low, high = RATE_RANGE_HZ
    if not low <= rate <= high:
        raise AudioError(
            f"The audio file '{path}' claims a sample rate of {rate} Hz; rates from {low} to "
            f"{high} Hz are read, so re-export it as 16 kHz WAV."
        )
    if not 1 <= channels <= _MAX_CHANNELS:
        raise AudioError(
            f"The audio file '{path}' claims {channels} channels; 1 to {_MAX_CHANNELS} are read."
        )
    if frames > MAX_DURATION_S * rate:
        raise AudioError(
            f"The audio file '{path}' is {frames / rate:.0f} s long; give at most "
            f"{MAX_DURATION_S:.0f} s of speech."
        )


def _decode(path: Path) -> np.ndarray:
    """soundfile for WAV, FLAC and OGG; PyAV (FFmpeg) for MP3 and anything soundfile cannot read.

    MP3 goes straight to PyAV: libsndfile's MP3 decoder prints notes on stderr for bad files.
    """
    if path.suffix.lower() in _SNDFILE_SUFFIXES:
        import soundfile as sf

        try:
            info = sf.info(str(path))
        except (sf.LibsndfileError, RuntimeError, ValueError, TypeError):
            info = None
        if info is not None:
            _check_header(path, info.samplerate, info.channels, info.frames)
            try:
                samples, rate = sf.read(str(path), dtype="float32", always_2d=True)
                return _to_mono_16k(samples, rate)
            except (sf.LibsndfileError, RuntimeError, ValueError, TypeError):
                pass
    try:
        import av
        from faster_whisper.audio import decode_audio

        return decode_audio(str(path), sampling_rate=SAMPLE_RATE)
    except (av.error.FFmpegError, ValueError, IndexError, StopIteration) as exc:
        raise AudioError(
            f"The file '{path}' is not audio that can be decoded ({type(exc).__name__}); "
            f"give a {_FORMATS} file."
        ) from None


def check_samples(samples: np.ndarray, name: str) -> np.ndarray:
    """Refuse audio no instruction can be in: empty, non-finite, too short, or silent."""
    samples = np.asarray(samples, dtype=np.float32)
    if samples.ndim == 2:
        samples = samples.mean(axis=1)
    if samples.ndim != 1:
        raise AudioError(
            f"The audio {name} must be a 1-D array of samples, not shape {samples.shape}."
        )
    if samples.size == 0:
        raise AudioError(f"The audio {name} is empty; record or give a file with speech in it.")
    if not np.all(np.isfinite(samples)):
        raise AudioError(
            f"The audio {name} holds NaN or infinite samples; re-export it as PCM audio."
        )
    duration = samples.size / SAMPLE_RATE
    if duration < MIN_DURATION_S:
        raise AudioError(
            f"The audio {name} is only {duration:.2f} s long; give at least {MIN_DURATION_S} s of speech."
        )
    if float(np.max(np.abs(samples))) < _SILENCE_PEAK:
        raise AudioError(
            f"No speech detected in the audio {name}: it is silent; check the microphone or file."
        )
    return samples


def load_audio(source: str | os.PathLike[str]) -> np.ndarray:
    """Read an audio file (WAV, FLAC, MP3, OGG, ...) as 16 kHz mono float32 in [-1, 1].

    Raises AudioError with one sentence for a missing, empty, undecodable, too short or
    silent file.
    """
    path = Path(source)
    if not path.exists():
        raise AudioError(
            f"The audio file '{path}' does not exist; give the path of a {_FORMATS} file."
        )
    if not path.is_file():
        raise AudioError(f"'{path}' is not a file; give the path of a {_FORMATS} file.")
    if path.stat().st_size == 0:
        raise AudioError(
            f"The audio file '{path}' is empty (0 bytes); give a {_FORMATS} file with speech."
        )
    if path.stat().st_size > MAX_FILE_BYTES:
        raise AudioError(
            f"The audio file '{path}' is larger than {MAX_FILE_BYTES >> 20} MiB; give at most "
            f"{MAX_DURATION_S:.0f} s of speech."
        )
    samples = check_samples(_decode(path), f"'{path}'")
    if samples.size > MAX_DURATION_S * SAMPLE_RATE:
        raise AudioError(
            f"The audio file '{path}' is {samples.size / SAMPLE_RATE:.0f} s long; give at most "
            f"{MAX_DURATION_S:.0f} s of speech."
        )
    return samples
