"""The always-on listener inside ``drive``: ``--listen`` (microphone) or ``--say T:FILE``.

The same ``voice.drive.VoiceLoop`` as ``run``, on the robot's clock: its stream time is the
frame stamp minus the stamp of the first frame ``drive`` received, so ``--say 5:stop.wav``
is heard 5 s of robot time into the drive. Before each frame's step ``hear`` feeds the
audio up to the frame and applies what was heard to the navigator; it reports a new hold
(a stop word: ``drive`` publishes a zero command at once, before the step) and a changed
plan. Whisper results are taken when they are ready and never waited for: a live control
loop must not stall on a transcription (``run`` waits, to keep simulated time exact).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from adverbnav.messages import Status
from adverbnav.plan import Plan

__all__ = ["BusVoice", "Heard"]


@dataclass
class Heard:
    """What one frame's listening did."""

    held: bool = False
    """A stop word held the navigator now (it was driving)."""
    plan: Plan | None = None
    """The navigator's plan when an amendment changed it, else None."""
    events: list[dict[str, Any]] = field(default_factory=list)
    """New voice events as run events (t on the robot's clock, kind, detail, source 'voice',
    channel, action, readback, speech_end, processing_s)."""


class _NoWait:
    """The listener as ``VoiceLoop`` sees it in ``drive``: ``due`` never blocks."""

    def __init__(self, listener: Any) -> None:
        self._listener = listener

    def due(self, t: float, wait: bool = True) -> list[Any]:
        return self._listener.due(t, wait=False)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._listener, name)


class BusVoice:
    """The listener of one drive (built on its first plan; ``close`` at the end)."""

    def __init__(self, config: Any, plan: Plan, seed: int = 0) -> None:
        from adverbnav.voice.drive import VoiceLoop

        self.config = config
        self.loop = VoiceLoop(config, plan, seed)
        self.loop.listener = _NoWait(self.loop.listener)
        self.t0: float | None = None
        """Robot time of the first frame (the stream's zero)."""
        self._t = 0.0
        self._seen = 0

    def new_plan(self, plan: Plan) -> None:
        """A plan from the bus replaces the one amendments apply to (no undo across it)."""
        editor = self.loop.editor
        editor.plan, editor.leg_index = plan, 0
        editor.history.clear()

    def start(self, t: float) -> None:
        """A frame stamped ``t`` arrived: the first one sets the stream's zero."""
        if self.t0 is None:
            self.t0 = t

    def hear(self, nav: Any, t: float, speed_mps: float) -> Heard:
        """Feed the audio up to robot time ``t`` and act on it, before the step at ``t``."""
        self.start(t)
        self._t = max(self._t, t - self.t0)
        was, plan = nav.status, nav.plan
        self.loop.before_step(nav, self._t, speed_mps)
        return Heard(
            held=was is not Status.HELD and nav.status is Status.HELD,
            plan=nav.plan if nav.plan is not plan else None,
            events=self._new_events(),
        )

    def _new_events(self) -> list[dict[str, Any]]:
        """The listener's new events as run events: t, kind, detail (the text or the action),
        source 'voice' and the rest of the record."""
        from adverbnav.voice.events import event_dict

        events = self.loop.listener.events
        fresh = []
        for event in events[self._seen :]:
            record = self.robot_event(event_dict(event))
            detail = record.pop("text", "") or record.get("action", "")
            fresh.append({"t": record.pop("t"), "kind": record.pop("kind"), "detail": detail,
                          **record})  # fmt: skip
        self._seen = len(events)
        return fresh

    def robot_event(self, record: dict[str, Any]) -> dict[str, Any]:
        """A voice record with its stream times turned into robot times."""
        t0 = self.t0 or 0.0
        out = dict(record)
        for key in ("t", "speech_end", "heard_t", "command_t", "word_end"):
            if out.get(key) is not None:
                out[key] = round(out[key] + t0, 4)
        return out

    def finish(self, nav: Any) -> dict[str, Any]:
        """Hand the last speech to Whisper, apply what is ready; the ``voice`` summary."""
        self.loop.finish(nav, self._t)
        summary = self.loop.summary(nav)
        summary["stops"] = [self.robot_event(s) for s in summary["stops"]]
        summary["amendments"] = [self.robot_event(a) for a in summary["amendments"]]
        summary["clock"] = "robot time (s), first frame at t0"
        summary["t0"] = self.t0
        return summary

    def remaining_events(self) -> list[dict[str, Any]]:
        """Voice events logged since the last ``hear`` (by ``finish``)."""
        return self._new_events()

    def close(self) -> None:
        self.loop.close()
