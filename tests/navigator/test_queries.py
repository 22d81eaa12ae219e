"""What the segmenter is asked on a leg."""

from __future__ import annotations

from adverbnav.navigator.queries import fallback_terrains, leg_queries, preferred_terrain
from adverbnav.plan import Leg

HAZARDS = ("drop", "water")
OBSTACLES = ("rock", "barrier")


def test_queries_are_terrain_avoid_hazards_obstacles_landmark_passed_fallback_other():
    leg = Leg(terrain=["sandy road"], avoid=["grass"], speed=1.5, until="red barn")
    queries = leg_queries(leg, HAZARDS, OBSTACLES, passed="parked car", fallback=["asphalt road"])
    assert queries == [
        "sandy road", "grass", "drop", "water", "rock", "barrier", "red barn", "parked car",
        "asphalt road", "other",
    ]  # fmt: skip


def test_a_leg_without_terrain_asks_for_a_generic_road_and_nothing_twice():
    leg = Leg(terrain=[], avoid=["water"], speed=3.0, until="rock")
    assert preferred_terrain(leg) == ["road"]
    queries = leg_queries(leg, HAZARDS, OBSTACLES, passed="rock")
    assert queries == ["road", "water", "drop", "rock", "barrier", "other"]


def test_fallback_is_the_previous_terrain_the_new_leg_neither_prefers_nor_avoids():
    new = Leg(terrain=["sandy road"], avoid=["gravel road"], speed=1.5)
    assert fallback_terrains(["asphalt road", "gravel road", "sandy road"], new) == ["asphalt road"]
