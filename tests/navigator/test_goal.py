"""The goal on hand-made bird's-eye grids: ray reaches, fan choice at forks, the arc path."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from adverbnav.navigator.goal import (
    GoalSettings,
    RayFan,
    arc_path,
    choose_direction,
    fork_branches,
    runs,
    wins,
)

S = GoalSettings()
NY, NX = 120, 100  # y from -6 to 6 m, x from 0 to 10 m at 0.1 m
XS = S.x_m[0] + (np.arange(NX) + 0.5) * S.resolution_m
YS = S.y_m[0] + (np.arange(NY) + 0.5) * S.resolution_m
GX, GY = np.meshgrid(XS, YS)
FAN = RayFan(np.ones((NY, NX), bool), S)


def road(angle_deg: float, half_width_m: float = 1.5, start_m: float = 0.0) -> np.ndarray:
    """Cells within ``half_width_m`` of a straight road from the car at ``angle_deg``."""
    a = math.radians(angle_deg)
    along = GX * math.cos(a) + GY * math.sin(a)
    across = -GX * math.sin(a) + GY * math.cos(a)
    return (np.abs(across) <= half_width_m) & (along >= start_m)


def direction(preferred: np.ndarray, last: float = 0.0, speed: float = 0.0):
    return choose_direction(FAN.reaches(preferred), FAN.angles, last, speed, S)


def test_a_straight_road_gives_a_goal_straight_ahead_at_the_lookahead_distance():
    angle, distance = direction(road(0.0))
    assert angle == pytest.approx(0.0, abs=1e-9)
    assert distance == pytest.approx(S.lookahead_m)
    _, faster = direction(road(0.0), speed=2.0)
    assert faster == pytest.approx(S.lookahead_m + 2.0 * S.lookahead_s)


def test_the_goal_follows_a_road_that_bends_away():
    angle, _ = direction(road(30.0), speed=2.0)
    assert math.radians(15.0) < angle < math.radians(40.0)
    angle, _ = direction(road(-30.0), speed=2.0)
    assert -math.radians(40.0) < angle < -math.radians(15.0)


def test_at_a_fork_the_branch_nearest_the_previous_direction_wins():
    fork = road(0.0, start_m=0.0) & (GX < 3.0) | road(35.0, 1.0, 2.0) | road(-35.0, 1.0, 2.0)
    left, _ = direction(fork, last=0.2, speed=3.0)
    right, _ = direction(fork, last=-0.2, speed=3.0)
    assert left > 0.05 and right < -0.05


def test_no_preferred_terrain_keeps_the_previous_direction_and_reports_no_reach():
    angle, reach = direction(np.zeros((NY, NX), bool), last=0.3)
    assert angle == 0.3 and reach < S.min_reach_m


def test_a_gap_narrower_than_the_car_is_not_driven_through_a_wide_one_is():
    def barrier_with_gap(half_gap_m: float) -> np.ndarray:
        cells = road(0.0)
        across = ((XS > 3.0) & (XS < 4.0))[None, :] & (np.abs(YS) >= half_gap_m)[:, None]
        cells[across] = False  # a 1 m thick barrier across the road, open in the middle
        return cells

    assert FAN.reaches(barrier_with_gap(0.15)).max() < 3.1  # 0.3 m: the car does not fit
    assert FAN.reaches(barrier_with_gap(0.6)).max() > 9.0  # 1.2 m: it does


def test_holes_as_small_as_lane_markings_are_closed():
    dashed = road(0.0)
    dashed[(np.abs(YS) < 0.05)[:, None] & ((XS % 1.0) < 0.3)[None, :]] = False
    assert FAN.reaches(dashed)[len(FAN.angles) // 2] > 9.0


def test_cells_under_the_hood_count_as_the_terrain_the_car_is_on():
    preferred = road(0.0)
    preferred[:, S.near_field_m - S.clearance_m - 0.05 > XS] = False  # hidden by the hood
    assert FAN.reaches(preferred).max() > 9.0


def test_the_arc_starts_along_the_heading_and_ends_at_the_goal():
    state = np.array([2.0, 1.0, 0.5, 1.0, 0.0])
    angle, distance = 0.4, 3.0
    goal_vehicle = distance * np.array([math.cos(angle), math.sin(angle)])
    path = arc_path(state, angle, goal_vehicle)
    c, s = math.cos(state[2]), math.sin(state[2])
    goal_world = state[:2] + [c * goal_vehicle[0] - s * goal_vehicle[1],
                              s * goal_vehicle[0] + c * goal_vehicle[1]]  # fmt: skip
    assert path.shape == (10, 2)
    assert path[-1] == pytest.approx(goal_world, abs=1e-9)
    first = (path[0] - state[:2]) / np.hypot(*(path[0] - state[:2]))
    assert first @ [c, s] > 0.99  # leaves along the heading
    straight = arc_path(state, 0.0, np.array([2.0, 0.0]))
    assert straight[-1] == pytest.approx(state[:2] + 2.0 * np.array([c, s]))


def test_wins_and_runs():
    cells = np.array([[[0.6, 0.2]], [[0.3, 0.35]], [[0.1, 0.45]]])  # 3 queries, 1x2 cells
    assert wins(cells, [0]).tolist() == [[True, False]]
    assert wins(cells, [0, 1]).tolist() == [[True, True]]  # 0.2 + 0.35 beats 0.45
    assert wins(cells, [0, 1, 2]).all()
    assert runs(np.array([1, 1, 0, 1, 0, 0, 1], bool)) == [(0, 1), (3, 3), (6, 6)]
    assert runs(np.zeros(3, bool)) == []


def test_a_said_turn_takes_the_leftmost_or_rightmost_branch_whatever_the_heading():
    fork = road(0.0, start_m=0.0) & (GX < 3.0) | road(35.0, 1.0, 2.0) | road(-35.0, 1.0, 2.0)
    reaches = FAN.reaches(fork)
    assert len(fork_branches(reaches, 3.0, S)) == 2
    left, _ = choose_direction(reaches, FAN.angles, -0.2, 3.0, S, turn="left")
    right, _ = choose_direction(reaches, FAN.angles, 0.2, 3.0, S, turn="right")
    assert left > 0.05 and right < -0.05


def test_a_straight_road_has_no_fork_and_a_turn_changes_nothing_there():
    reaches = FAN.reaches(road(0.0))
    assert fork_branches(reaches, 3.0, S) == []
    plain = choose_direction(reaches, FAN.angles, 0.0, 3.0, S)
    assert choose_direction(reaches, FAN.angles, 0.0, 3.0, S, turn="left") == plain


def _reaches_ray_by_ray(fan: RayFan, preferred: np.ndarray) -> np.ndarray:
    """The rule of ``RayFan.reaches`` written out one ray at a time (the reference)."""
    good = preferred.astype(np.uint8)
    good = cv2.morphologyEx(good, cv2.MORPH_CLOSE, fan._hole)
    good = cv2.erode(good, fan._clear).ravel().astype(bool)
    out = np.zeros(len(fan.cells))
    for i, (dist, cells) in enumerate(zip(fan.distances, fan.cells, strict=True)):
        if len(cells) == 0:
            continue
        inside = good[cells] | (dist < fan.settings.near_field_m)
        head = inside[: max(1, len(inside) // 6)]
        if not head.any():
            continue
        start = int(np.argmax(head))
        run = inside[start:]
        end = start + (int(np.argmin(run)) if not run.all() else len(run))
        out[i] = dist[end - 1]
    return out


def test_reaches_follow_the_ray_by_ray_rule_on_random_grids():
    rng = np.random.default_rng(8)
    visible = np.ones(FAN.shape, bool)
    visible[:, :8] = False  # rays that start late
    visible[:20, :] = False  # and rays that never enter the view
    for fan in (FAN, RayFan(visible, S)):
        for share in (0.0, 0.3, 0.7, 0.95, 1.0):
            smooth = cv2.GaussianBlur(rng.random(fan.shape), (0, 0), 4.0)
            preferred = smooth > np.quantile(smooth, 1.0 - share) if share < 1.0 else smooth >= 0
            assert np.array_equal(fan.reaches(preferred), _reaches_ray_by_ray(fan, preferred))
