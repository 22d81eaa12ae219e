"""The leg's said turn ("take the left branch") and the fork it is meant for.

A said turn holds from the first frame that sees a fork ahead (``goal.fork_branches``) until
``passed_frames`` frames in a row see none: the car has taken the branch, and the turn is used
up for the rest of the leg. Before any fork is seen it holds too, so the car keeps to the said
side while approaching one.
"""

from __future__ import annotations

import numpy as np

from adverbnav.navigator import goal
from adverbnav.navigator.goal import GoalSettings

__all__ = ["TurnWatch"]


class TurnWatch:
    """``pending(turn, reaches, speed)`` -> the turn to steer by this frame, or None."""

    def __init__(self, passed_frames: int, settings: GoalSettings) -> None:
        self.passed_frames = passed_frames
        self.settings = settings
        self.reset()

    def reset(self) -> None:
        """A new leg: its turn is still to be taken."""
        self.done = False
        self._at_fork = False
        self._no_fork_frames = 0
        self._note: str | None = None

    def pending(self, turn: str | None, reaches: np.ndarray, speed: float) -> str | None:
        """``turn`` while it is still to be taken, given the fan's ``reaches`` (m) at
        ``speed`` (m/s); None once used up (or when the leg says none)."""
        if turn is None or self.done:
            return None
        if goal.fork_branches(reaches, speed, self.settings):
            if not self._at_fork:
                self._note = f"took the {turn} branch at the fork (as said)"
            self._at_fork = True
            self._no_fork_frames = 0
        elif self._at_fork:
            self._no_fork_frames += 1
            if self._no_fork_frames >= self.passed_frames:
                self.done = True
        return turn

    def take_note(self) -> str | None:
        """The message of a fork just reached (once), else None."""
        note, self._note = self._note, None
        return note
