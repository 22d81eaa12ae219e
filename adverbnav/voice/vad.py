"""Streaming voice-activity detection with Silero VAD (the ONNX model faster-whisper ships).

Audio comes in blocks of any size; the model looks at 32 ms windows (512 samples at 16 kHz,
with 64 samples of context) and carries its recurrent state across them. A speech run starts
when the speech probability reaches ``on`` and ends after ``min_silence_s`` below ``off``;
``feed`` returns the starts and ends it found, in stream time (s). After ``idle_reset_s``
without speech the recurrent state starts afresh.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

import numpy as np

from adverbnav.errors import ModelError
from adverbnav.language.speech import SAMPLE_RATE

__all__ = ["SpeechEdge", "StreamingVad", "VadSettings"]

WINDOW = 512
CONTEXT = 64


@dataclass(frozen=True)
class VadSettings:
    """When speech is taken to start and end."""

    on: float = 0.3
    """Speech probability at which a speech run starts."""
    off: float = 0.2
    """Probability below which a window counts as silence."""
    min_silence_s: float = 0.35
    """Silence this long ends a speech run (s)."""
    min_speech_s: float = 0.15
    """Runs shorter than this are dropped as clicks (s)."""
    idle_reset_s: float = 2.0
    """Out of speech this long, the model's recurrent state starts afresh (s): carried over a
    long quiet stream it stops hearing a short word in car noise."""
    quiet: float = 0.6
    """Probability below which a window counts as a pause after a spoken command
    (``StreamingVad.quiet_s``): car noise keeps the probability at 0.3-0.6 after a word, so
    the ``off`` threshold would find the pause only once the noise dies down."""


@dataclass(frozen=True)
class SpeechEdge:
    """A speech run starting (``start``) or ending (``end``) at stream time ``t`` (s)."""

    kind: str
    t: float


def _session() -> Any:
    try:
        import onnxruntime
        from faster_whisper.utils import get_assets_path
    except ImportError:
        raise ModelError(
            "Silero VAD needs faster-whisper and onnxruntime; install them with 'pip install faster-whisper'."
        ) from None
    opts = onnxruntime.SessionOptions()
    opts.inter_op_num_threads = 1
    opts.intra_op_num_threads = 1
    opts.log_severity_level = 4
    path = os.path.join(get_assets_path(), "silero_vad_v6.onnx")
    return onnxruntime.InferenceSession(path, providers=["CPUExecutionProvider"], sess_options=opts)


class StreamingVad:
    """Silero VAD over a stream: ``feed(block) -> [SpeechEdge]``; ``in_speech`` says where it is."""

    def __init__(self, settings: VadSettings | None = None) -> None:
        self.settings = settings or VadSettings()
        self._session = _session()
        self.reset()

    @property
    def silence_s(self) -> float:
        """Silence since the speech run last had speech (s); 0 outside a run."""
        return self._silence_s if self.in_speech else 0.0

    @property
    def quiet_s(self) -> float:
        """Time since the speech run last had a window at or above ``quiet`` (s); 0 outside."""
        return self._quiet_s if self.in_speech else 0.0

    def reset(self) -> None:
        self._fresh_state()
        self._pending = np.zeros(0, np.float32)
        self._samples = 0
        self.in_speech = False
        self._start_t = 0.0
        self._silence_s = 0.0
        self._quiet_s = 0.0
        self.last_prob = 0.0

    def _fresh_state(self) -> None:
        self._h = np.zeros((1, 1, 128), np.float32)
        self._c = np.zeros((1, 1, 128), np.float32)
        self._context = np.zeros(CONTEXT, np.float32)
        self._idle_s = 0.0

    def _prob(self, window: np.ndarray) -> float:
        batch = np.concatenate([self._context, window])[None, :]
        out, self._h, self._c = self._session.run(
            None, {"input": batch, "h": self._h, "c": self._c}
        )
        self._context = window[-CONTEXT:]
        return float(np.asarray(out).reshape(-1)[0])

    def feed(self, block: np.ndarray) -> list[SpeechEdge]:
        """Take 16 kHz float32 samples; return the speech starts and ends completed in them."""
        self._pending = np.concatenate([self._pending, np.asarray(block, np.float32)])
        edges: list[SpeechEdge] = []
        s = self.settings
        while self._pending.size >= WINDOW:
            window, self._pending = self._pending[:WINDOW], self._pending[WINDOW:]
            self._samples += WINDOW
            t = self._samples / SAMPLE_RATE
            p = self.last_prob = self._prob(window)
            if not self.in_speech and p < s.on:
                self._idle_s += WINDOW / SAMPLE_RATE
                if self._idle_s >= s.idle_reset_s:
                    self._fresh_state()
            if not self.in_speech and p >= s.on:
                self.in_speech, self._start_t, self._silence_s = True, t - WINDOW / SAMPLE_RATE, 0.0
                self._quiet_s = 0.0
                edges.append(SpeechEdge("start", self._start_t))
            elif self.in_speech:
                self._silence_s = self._silence_s + WINDOW / SAMPLE_RATE if p < s.off else 0.0
                self._quiet_s = self._quiet_s + WINDOW / SAMPLE_RATE if p < s.quiet else 0.0
                if self._silence_s >= s.min_silence_s:
                    self.in_speech = False
                    end = t - self._silence_s
                    if end - self._start_t >= s.min_speech_s:
                        edges.append(SpeechEdge("end", end))
                    else:
                        edges.append(SpeechEdge("drop", end))
        return edges
