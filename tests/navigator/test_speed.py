"""The speed cap policy: the leg's speed, curvature, uncertainty, lost terrain."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adverbnav.navigator.speed import (
    SpeedSettings,
    braking_distance,
    goal_distance,
    goal_point,
    lost_too_long,
    near_uncertainty,
    speed_cap,
)

S = SpeedSettings()


def test_straight_ahead_the_cap_is_the_legs_speed():
    assert speed_cap(3.0, 0.0, 4.0, 0.0, None, S) == 3.0


def test_a_curved_arc_lowers_the_cap_to_the_lateral_acceleration_limit():
    angle, distance = 0.5, 2.0
    curvature = 2.0 * math.sin(angle) / distance
    cap = speed_cap(3.0, angle, distance, 0.0, None, S)
    assert cap == pytest.approx(math.sqrt(S.lateral_accel_mps2 / curvature))
    assert cap**2 * curvature == pytest.approx(S.lateral_accel_mps2)
    assert speed_cap(3.0, -angle, distance, 0.0, None, S) == cap  # either side


def test_uncertain_terrain_and_lost_terrain_lower_the_cap():
    assert speed_cap(3.0, 0.0, 4.0, 0.5, None, S) == pytest.approx(3.0 * S.uncertain_factor)
    assert speed_cap(3.0, 0.0, 4.0, 0.0, 0.5, S) == 3.0  # lost only briefly
    assert speed_cap(3.0, 0.0, 4.0, 0.0, 2.0, S) == pytest.approx(3.0 * S.lost_factor)
    assert not lost_too_long(None, S) and not lost_too_long(4.9, S)
    assert lost_too_long(S.lost_stop_after_s, S)


def test_goal_geometry_and_braking():
    assert goal_distance(0.3, 1.2, 7.0) == 1.2 and goal_distance(9.0, 1.2, 7.0) == 7.0
    assert goal_point(math.pi / 2, 2.0) == pytest.approx(np.array([0.0, 2.0]))
    assert braking_distance(2.0, 4.0, 1.0) == pytest.approx(0.5)
    assert braking_distance(2.0, 4.0, 0.5) == pytest.approx(1.0)  # slippery: twice as far
    assert braking_distance(-1.0, 4.0, 1.0) == 0.0


def test_near_uncertainty_counts_only_the_lower_part_of_the_frame():
    uncertain = np.zeros((60, 80), bool)
    uncertain[:33] = True  # the far field and the sky
    assert near_uncertainty(uncertain) == 0.0
    uncertain[45:] = True
    assert near_uncertainty(uncertain) == pytest.approx(15 / 27)
