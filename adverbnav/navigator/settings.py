"""What the navigator is configured with: the goal, the speed cap, the landmarks and the legs.

One frozen settings object per navigator; the parts take their own sections (``goal``,
``speed``, ``landmarks``), the executive the rest.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from adverbnav.navigator.goal import GoalSettings
from adverbnav.navigator.landmarks import TrackSettings
from adverbnav.navigator.speed import SpeedSettings

__all__ = ["NavigatorSettings"]


@dataclass(frozen=True)
class NavigatorSettings:
    """How perception becomes a goal, a speed cap and leg switches."""

    dt: float = 0.1
    """Control period (s); one camera frame per step."""
    hazards: tuple[str, ...] = ("drop", "water")
    """Terrains always queried and kept away from, unless a leg prefers one ("drive through
    the water": then it is that leg's terrain; a spoken amendment to one is asked back)."""
    obstacles: tuple[str, ...] = ("rock", "orange cone", "barrier")
    """Objects always queried and never driven into: named, they do not pass for road
    (a grey rock on grey asphalt is 'other' only to a model that has seen it as such)."""
    goal: GoalSettings = field(default_factory=GoalSettings)
    """The bird's-eye grid and the goal on it."""
    speed: SpeedSettings = field(default_factory=SpeedSettings)
    """The speed cap."""
    landmarks: TrackSettings = field(default_factory=TrackSettings)
    """Sighting and placing the landmark that ends a leg."""
    attitude_projection: bool = True
    """Where the measurements carry an IMU attitude (roll, pitch), aim the bird's-eye grid
    with it over the ground plane low-passed from it (``geometry.attitude``); without an
    attitude the flat projection stays."""
    terrain_confirm_frames: int = 5
    """Frames in a row a new leg's terrain must be seen before the old one is left."""
    control_failures_to_stop: int = 5
    """Consecutive solver failures that end the run in a safe stop."""
    stop_speed_mps: float = 0.05
    """Speed under which a stop counts as done (m/s)."""
    stop_margin_m: float = 1.5
    """Distance short of the last landmark at which the car should stand (m)."""
    fork_passed_frames: int = 10
    """Frames in a row without a fork after one was seen: the leg's said turn is used up."""
