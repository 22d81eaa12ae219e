"""One utterance from the microphone (sounddevice): Enter starts, Enter or a pause after
speech stops (:class:`SilenceEndpointer`)."""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import IO, Any

import numpy as np

from adverbnav.errors import AudioError
from adverbnav.language.audio import SAMPLE_RATE, check_samples

__all__ = ["RecordSettings", "SilenceEndpointer", "open_sounddevice", "record"]


@dataclass(frozen=True)
class RecordSettings:
    """How one utterance is taken from the microphone."""

    max_s: float = 30.0
    """Longest recording (s)."""
    silence_s: float = 1.5
    """A pause this long after speech ends the recording (s); 0 waits for Enter only."""
    threshold_dbfs: float = -40.0
    """Blocks louder than this (dB re full scale) count as speech."""
    block_s: float = 0.05
    """Length of one block the endpointer looks at (s)."""
    device: int | str | None = None
    """sounddevice input device (index or name); None: the system default."""


class SilenceEndpointer:
    """Says when an utterance is over: speech was heard, then ``silence_s`` of quiet."""

    def __init__(self, settings: RecordSettings | None = None) -> None:
        self.settings = settings or RecordSettings()
        self._threshold = 10.0 ** (self.settings.threshold_dbfs / 20.0)
        self.heard_speech = False
        self._quiet_s = 0.0

    def feed(self, block: np.ndarray) -> bool:
        """Take one block of samples; True once the utterance has ended."""
        seconds = block.size / SAMPLE_RATE
        rms = float(np.sqrt(np.mean(np.square(block, dtype=np.float64)))) if block.size else 0.0
        if rms >= self._threshold:
            self.heard_speech = True
            self._quiet_s = 0.0
        elif self.heard_speech:
            self._quiet_s += seconds
        return (
            self.settings.silence_s > 0
            and self.heard_speech
            and self._quiet_s >= self.settings.silence_s
        )


def open_sounddevice() -> Any:
    """The sounddevice module, or AudioError saying what to install (it or PortAudio)."""
    try:
        import sounddevice
    except ImportError:
        raise AudioError(
            "sounddevice is not installed, so no microphone can be opened; install it with "
            "'pip install sounddevice' or use 'adverbnav parse --audio FILE'."
        ) from None
    except OSError:
        raise AudioError(
            "The PortAudio library is missing, so no microphone can be opened; install it "
            "(Debian/Ubuntu: apt-get install libportaudio2) or use 'adverbnav parse --audio FILE'."
        ) from None
    return sounddevice


def record(
    settings: RecordSettings | None = None,
    wait_for_enter: bool = True,
    stdin: IO[str] | None = None,
    say: Callable[[str], None] | None = None,
) -> np.ndarray:
    """Record one utterance from the microphone as 16 kHz mono float32.

    With ``wait_for_enter`` it waits for Enter before it listens; it stops on Enter, on a
    pause after speech (``silence_s``) or at ``max_s``. No PortAudio or no input device
    raises AudioError with what to do.
    """
    settings = settings or RecordSettings()
    stdin = stdin or sys.stdin
    say = say or (lambda line: print(line, file=sys.stderr, flush=True))
    sd = open_sounddevice()
    try:
        sd.check_input_settings(
            device=settings.device, channels=1, samplerate=SAMPLE_RATE, dtype="float32"
        )
    except Exception as exc:  # PortAudio reports a missing device in several ways
        raise AudioError(
            f"No usable microphone ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__}); "
            "connect one, pick it with --device, or use 'adverbnav parse --audio FILE'."
        ) from None
    if wait_for_enter:
        say("Press Enter, then speak the instruction.")
        stdin.readline()
    done = threading.Event()
    blocks: list[np.ndarray] = []
    endpointer = SilenceEndpointer(settings)
    limit = int(settings.max_s * SAMPLE_RATE)

    def on_block(indata: np.ndarray, frames: int, t: Any, status: Any) -> None:
        block = indata[:, 0].copy()
        blocks.append(block)
        if endpointer.feed(block) or sum(b.size for b in blocks) >= limit:
            done.set()

    def on_enter() -> None:
        if stdin.readline():  # EOF (no terminal) leaves the pause and max_s to stop it
            done.set()

    threading.Thread(target=on_enter, daemon=True).start()
    say("Listening... (Enter or a pause stops)")
    try:
        with sd.InputStream(
            samplerate=SAMPLE_RATE,
            channels=1,
            dtype="float32",
            blocksize=int(settings.block_s * SAMPLE_RATE),
            device=settings.device,
            callback=on_block,
        ):
            done.wait(timeout=settings.max_s + 1.0)
    except sd.PortAudioError as exc:
        raise AudioError(
            f"The microphone could not be opened ({exc}); check it and try again."
        ) from None
    samples = np.concatenate(blocks) if blocks else np.zeros(0, np.float32)
    return check_samples(samples, "from the microphone")
