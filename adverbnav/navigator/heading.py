"""Which way to drive this frame, and what that choice remembers from frame to frame.

The goal direction is chosen on the cells where the leg's preferred terrain wins (ray fans,
``goal.choose_direction``), steered by the leg's said turn while it is pending. Just after a
leg switch the new terrain must be seen ``confirm_frames`` frames in a row before the old
one is left: until then the previous leg's terrain counts as preferred too, and its goal is
taken where it reaches far enough (or where the new terrain is not seen at all). The time
the preferred terrain has been out of view feeds the speed cap and the safe stop.
"""

from __future__ import annotations

import numpy as np

from adverbnav.messages import EventKind, NavEvent
from adverbnav.navigator import goal
from adverbnav.navigator.goal import GoalSettings, RayFan
from adverbnav.navigator.queries import preferred_terrain
from adverbnav.navigator.turns import TurnWatch
from adverbnav.plan import Leg

__all__ = ["Heading"]


class Heading:
    """``choose(cells, leg, ...)`` -> (angle rad, reach m) of the goal; ``last_angle`` is the
    direction last driven, ``lost_since`` when the preferred terrain went out of view."""

    def __init__(
        self, fan: RayFan, settings: GoalSettings, confirm_frames: int, turns: TurnWatch
    ) -> None:
        self.fan = fan
        self.settings = settings
        self.confirm_frames = confirm_frames
        self.turns = turns
        self.reset()

    def reset(self) -> None:
        """A new run: straight ahead, the terrain not yet confirmed."""
        self.last_angle = 0.0
        self.new_leg()

    def new_leg(self) -> None:
        """A new leg: its terrain is still to be confirmed, and counts as in view."""
        self.terrain_frames = 0
        self.lost_since: float | None = None

    def choose(
        self,
        cells: np.ndarray,
        leg: Leg,
        queries: list[str],
        fallback: list[str],
        speed: float,
    ) -> tuple[float, float]:
        """(angle, reach) of the goal on ``leg``'s preferred terrain from the bird's-eye
        ``cells`` [Q, ny, nx] of ``queries``, or on the previous leg's terrain (``fallback``)
        while the new one is not (yet, or no longer) in steady view; ``speed`` in m/s."""
        g = self.settings
        speed = max(speed, 0.0)
        terrain = preferred_terrain(leg)
        preferred = goal.wins(cells, list(range(len(terrain))))
        angles = self.fan.angles
        reaches = self.fan.reaches(preferred)
        turn = self.turns.pending(leg.turn, reaches, speed)
        angle, reach = goal.choose_direction(reaches, angles, self.last_angle, speed, g, turn)
        seen = reach >= g.min_reach_m
        self.terrain_frames = self.terrain_frames + 1 if seen else 0
        if fallback and self.terrain_frames < self.confirm_frames:
            old = goal.wins(cells, [queries.index(f) for f in fallback] + list(range(len(terrain))))
            old_angle, old_reach = goal.choose_direction(
                self.fan.reaches(old), angles, self.last_angle, speed, g, turn
            )
            if old_reach >= g.min_reach_m or not seen:
                angle, reach = old_angle, old_reach
        return angle, reach

    def lost_for(
        self, reach: float, t: float, words: str, leg_index: int, events: list[NavEvent]
    ) -> float | None:
        """How long (s) the preferred terrain ``words`` has been out of view at ``t`` given
        this frame's ``reach``; None while it is in view. Going out of and back into view
        are events."""
        if reach >= self.settings.min_reach_m:
            if self.lost_since is not None:
                self.lost_since = None
                detail = f"'{words}' back in view"
                events.append(NavEvent(t, EventKind.TERRAIN_FOUND, detail, leg_index))
            return None
        if self.lost_since is None:
            self.lost_since = t
            detail = f"'{words}' not in view"
            events.append(NavEvent(t, EventKind.TERRAIN_LOST, detail, leg_index))
        return t - self.lost_since
