"""The speed cap handed to the MPC: pure functions of the leg's speed and what is in view.

The cap is the leg's speed, lowered where the goal arc curves more than the lateral
acceleration limit allows, where the preferred terrain is uncertain in the lower image, and
while the preferred terrain has been out of view for a while; out of view too long means a
safe stop (:func:`lost_too_long`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "SpeedSettings",
    "braking_distance",
    "goal_distance",
    "goal_point",
    "lost_too_long",
    "near_uncertainty",
    "speed_cap",
]


@dataclass(frozen=True)
class SpeedSettings:
    """How the cap follows the leg's speed and what is in view."""

    lateral_accel_mps2: float = 3.5
    """Lateral acceleration the cap allows on the goal arc (m/s^2, nominal ground)."""
    uncertain_share: float = 0.35
    """Share of uncertain pixels in the lower image above which the cap is lowered."""
    uncertain_factor: float = 0.7
    """Factor on the cap where the preferred terrain is uncertain."""
    lost_slow_after_s: float = 1.0
    """Preferred terrain unseen this long: drive at ``lost_factor`` of the cap (s)."""
    lost_stop_after_s: float = 5.0
    """Preferred terrain unseen this long: safe stop (s)."""
    lost_factor: float = 0.5
    """Factor on the cap while the preferred terrain is lost."""


def near_uncertainty(uncertain: np.ndarray) -> float:
    """Share of the uncertain cells in the lower 45 % of a frame's class map (the ground near
    the car), which the cap compares with ``uncertain_share``."""
    lower = uncertain[int(0.55 * uncertain.shape[0]) :]
    return float(lower.mean()) if lower.size else 0.0


def goal_distance(reach: float, min_m: float, max_m: float) -> float:
    """The goal's distance (m): the reach along the chosen ray, clipped to [min_m, max_m]."""
    return float(np.clip(reach, min_m, max_m))


def goal_point(angle: float, distance: float) -> np.ndarray:
    """Vehicle-frame goal (x forward, y left; m) at ``angle`` and ``distance``."""
    return np.array([distance * math.cos(angle), distance * math.sin(angle)])


def speed_cap(
    leg_speed: float,
    angle: float,
    distance: float,
    uncertain_share: float,
    lost_for_s: float | None,
    settings: SpeedSettings,
) -> float:
    """The cap (m/s) for a goal at ``angle`` and ``distance`` on the arc tangent to the heading.

    ``uncertain_share``: share of uncertain pixels in the lower image; ``lost_for_s``: how
    long the preferred terrain has been out of view (None: it is in view).
    """
    s = settings
    cap = leg_speed
    if lost_for_s is not None and s.lost_slow_after_s <= lost_for_s < s.lost_stop_after_s:
        cap *= s.lost_factor
    curvature = 2.0 * abs(math.sin(angle)) / distance
    if curvature > 1e-6:
        cap = min(cap, math.sqrt(s.lateral_accel_mps2 / curvature))
    if uncertain_share > s.uncertain_share:
        cap *= s.uncertain_factor
    return float(cap)


def lost_too_long(lost_for_s: float | None, settings: SpeedSettings) -> bool:
    """Whether the preferred terrain has been out of view long enough for a safe stop."""
    return lost_for_s is not None and lost_for_s >= settings.lost_stop_after_s


def braking_distance(speed: float, max_brake: float, traction: float) -> float:
    """Distance (m) to stop from ``speed`` braking at ``max_brake`` scaled by ``traction``."""
    speed = max(speed, 0.0)
    return speed**2 / (2.0 * max_brake * traction)
