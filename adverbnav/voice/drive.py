"""The listener inside a closed-loop run: audio in as simulated time passes, actions out.

Before each control step at simulated time ``t`` the run loop calls ``before_step``: audio not
yet heard goes to the listener in 20 ms chunks (from the ``--say`` schedule, or from the
microphone with ``--listen``); a spotted stop word holds the navigator (a safe stop, the plan
kept); the Whisper channel's results that are due change the plan, release a hold ("carry
on", or a conditional "stop at the tent") or hold it (a stop heard only by Whisper).

With ``--say`` the run loop advances the simulator through ``step_sim``: the audio of the
control period is heard as the period is simulated, and a stop word spotted inside it brakes
at that instant, as a robot whose listener publishes the brake command at once would; the
rest of the period runs on the brake. Each stop gets its latency: from the end of the word
(known for ``--say`` clips) to the brake command, processing included.
"""

from __future__ import annotations

import dataclasses
import math
import queue
from dataclasses import dataclass, field
from itertools import pairwise
from typing import Any

import numpy as np

from adverbnav.language.speech import SAMPLE_RATE
from adverbnav.messages import Status
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.events import VoiceAction, event_dict
from adverbnav.voice.feed import CHUNK_S, AudioSchedule, SaidClip
from adverbnav.voice.listener import Listener, ListenerSettings

__all__ = ["MicrophoneFeed", "VoiceConfig", "VoiceLoop"]


@dataclass(frozen=True)
class VoiceConfig:
    """Where the run's audio comes from."""

    say: tuple[SaidClip, ...] = ()
    """Clips put into the stream at their simulated times (``--say T:FILE``)."""
    listen: bool = False
    """Take the audio from the microphone instead (``--listen``)."""
    noise_rms: float | None = 0.01
    """RMS of the car's own noise under ``say`` clips; None for silence."""
    settings: ListenerSettings = field(default_factory=ListenerSettings)


class MicrophoneFeed:
    """The default input device as a queue of 20 ms blocks (sounddevice)."""

    def __init__(self) -> None:
        from adverbnav.language.microphone import open_sounddevice as _sounddevice

        sd = _sounddevice()
        self._blocks: queue.Queue[np.ndarray] = queue.Queue()
        self._stream = sd.InputStream(
            samplerate=SAMPLE_RATE, channels=1, dtype="float32",
            blocksize=int(CHUNK_S * SAMPLE_RATE),
            callback=lambda data, *_: self._blocks.put(data[:, 0].copy()),
        )  # fmt: skip
        self._stream.start()

    def take(self) -> np.ndarray:
        """Everything recorded since the last call."""
        blocks = []
        while not self._blocks.empty():
            blocks.append(self._blocks.get_nowait())
        return np.concatenate(blocks) if blocks else np.zeros(0, np.float32)

    def close(self) -> None:
        self._stream.stop()
        self._stream.close()


class VoiceLoop:
    """Feeds the listener during a run and applies what it hears to the navigator."""

    def __init__(self, config: VoiceConfig, plan: Any, seed: int = 0) -> None:
        self.config = config
        self.editor = PlanEditor(plan)
        self.listener = Listener(self.editor, config.settings)
        self.schedule = AudioSchedule(list(config.say), seed=seed, noise_rms=config.noise_rms)
        self.mic = MicrophoneFeed() if config.listen else None
        self.stops: list[dict[str, Any]] = []
        self.amendments: list[dict[str, Any]] = []
        self._t = 0.0
        self._ends = [c.t + c.speech_end_s for c in config.say if c.speech_end_s is not None]

    def before_step(self, nav: Any, t: float, speed_mps: float) -> None:
        """Feed audio up to ``t`` and act on what was heard, before the step at ``t``."""
        self.editor.leg_index = nav.leg_index
        if self.mic is not None:
            audio = self.mic.take()
            if audio.size:
                self._hear(nav, [audio], [t], speed_mps, earliest=t)
        else:
            self._hear_schedule(nav, t, speed_mps, earliest=t)
        self._t = max(self._t, t)
        for result in self.listener.due(t):
            self._act(nav, result, t)

    def step_sim(
        self, sim: Any, nav: Any, action: np.ndarray, t: float, dt: float, speed_mps: float
    ) -> tuple[Any, list[Any]]:
        """Advance ``sim`` from ``t`` by ``dt`` (s) while the period's audio is heard; a stop
        spotted inside the period brakes from the simulator substep it falls in."""
        if self.mic is not None:
            return sim.step(action, dt)
        substep = _substep_s(sim)
        brake_t = self._hear_schedule(nav, t + dt, speed_mps, earliest=t, grid=substep)
        first = math.ceil((brake_t - t) / substep - 1e-6) * substep if brake_t is not None else dt
        if first >= dt - substep / 2:
            return sim.step(action, dt)
        events: list[Any] = []
        measurements: list[Any] = []
        if first > 0:
            obs, events = sim.step(action, first)
            measurements = list(obs.measurements)
            if sim.done:
                return obs, events
        obs, more = sim.step(nav.brake_command().array(), dt - first)
        return dataclasses.replace(obs, measurements=measurements + obs.measurements), events + more

    def _hear_schedule(
        self, nav: Any, until: float, speed_mps: float, earliest: float, grid: float | None = None
    ) -> float | None:
        n = max(int(round((until - self._t) / CHUNK_S)), 0)
        edges = [self._t + i * CHUNK_S for i in range(n + 1)]
        chunks = [self.schedule.chunk(a, b, speed_mps) for a, b in pairwise(edges)]
        self._t = max(self._t, until)
        return self._hear(nav, chunks, edges[1:], speed_mps, earliest, grid)

    def _hear(
        self,
        nav: Any,
        chunks: list[np.ndarray],
        ends: list[float],
        speed: float,
        earliest: float,
        grid: float | None = None,
    ) -> float | None:
        """Feed chunks; a spotted stop holds the navigator. The brake time (s), or None.

        The brake is sent once the hit is processed: on the time ``grid`` counted from
        ``earliest`` (the simulator's substeps), or at ``earliest`` (the next control step)."""
        brake_t = None
        for chunk, end in zip(chunks, ends, strict=True):
            for hit in self.listener.feed(chunk, end):
                if nav.hold():
                    record = self._stop_record(
                        hit.word, hit.t, hit.processing_s, earliest, speed, grid
                    )
                    self.stops.append(record)
                    brake_t = record["command_t"] if brake_t is None else brake_t
        return brake_t

    def _act(self, nav: Any, result: Any, t: float) -> None:
        amendment = result.amendment
        if result.action is VoiceAction.STOP and nav.hold():
            self.stops.append(
                self._stop_record("whisper", result.end, result.processing_s, t, None)
            )
        elif result.action in (VoiceAction.RESUME, VoiceAction.RELEASE):
            nav.release()
        if (
            amendment is not None
            and amendment.applied
            and result.action in (VoiceAction.AMEND, VoiceAction.RELEASE)
        ):
            nav.amend(amendment.plan, amendment.leg_index)
        self.amendments.append(
            {
                "t": t, "text": result.text, "action": result.action,
                "kind": amendment.kind if amendment else None,
                "applied": bool(amendment and amendment.applied),
                "readback": amendment.readback if amendment else "",
                "speech_end": result.end, "latency_s": t - result.end,
            }
        )  # fmt: skip

    def _stop_record(
        self,
        word: str,
        heard_t: float,
        processing_s: float,
        t: float,
        speed: float | None,
        grid: float | None = None,
    ) -> dict[str, Any]:
        ends = [e for e in self._ends if e <= heard_t + 1e-9]
        word_end = ends[-1] if ends else None
        ready = heard_t + processing_s
        if grid is None:
            command_t = max(t, ready)
        else:
            command_t = t + max(math.ceil((ready - t) / grid - 1e-6), 0) * grid
        return {
            "word": word, "heard_t": heard_t, "processing_s": processing_s,
            "command_t": command_t, "speed_mps": speed,
            "word_end": word_end, "latency_s": None if word_end is None else command_t - word_end,
        }  # fmt: skip

    def finish(self, nav: Any, t: float) -> None:
        """Hand the last speech run to Whisper and apply what is due by ``t``."""
        self.listener.flush(t)
        for result in self.listener.due(t, wait=False):
            self._act(nav, result, t)

    def events(self) -> list[dict[str, Any]]:
        return [event_dict(e) for e in self.listener.events]

    def summary(self, nav: Any) -> dict[str, Any]:
        return {
            "stops": self.stops,
            "amendments": self.amendments,
            "held_at_end": nav.status is Status.HELD,
            "final_plan": self.editor.plan.to_dict(),
        }

    def close(self) -> None:
        self.listener.close()
        if self.mic is not None:
            self.mic.close()


def _substep_s(sim: Any) -> float:
    """The simulator's driver substep (s): the finest time a command can change at."""
    plant = getattr(sim, "plant", None)
    config = getattr(plant, "config", None)
    return float(getattr(config, "substep_s", None) or getattr(plant, "substep_s", 0.01))
