"""The text queries asked of the segmenter on a leg: a pure function of the leg and its past.

Order: the preferred terrains (or a generic ``road`` when the leg names none), the avoid list,
the hazards and obstacles (always asked: a robot never drives into them, and naming them
keeps the segmenter from calling them road), the landmark that ends the leg, the later legs'
landmarks (one seen first makes the plan skip ahead), the landmark just passed (so its pixels are not taken for terrain while it is still in view), the fallback
terrains, and ``other``.

The fallback terrains are the previous leg's, followed until the new leg's terrain is in
steady view ("after the sculpture take the sandy road": keep to the asphalt until the sandy
road appears).
"""

from __future__ import annotations

from collections.abc import Sequence

from adverbnav.plan import Leg, Plan

__all__ = [
    "GENERIC_TERRAIN",
    "OTHER",
    "fallback_terrains",
    "later_landmarks",
    "leg_queries",
    "preferred_terrain",
    "terrain_words",
]

GENERIC_TERRAIN = "road"
OTHER = "other"


def preferred_terrain(leg: Leg) -> list[str]:
    """The leg's terrains, most preferred first, or the generic terrain when it names none."""
    return list(leg.terrain) or [GENERIC_TERRAIN]


def leg_queries(
    leg: Leg,
    hazards: Sequence[str],
    obstacles: Sequence[str],
    passed: str | None = None,
    fallback: Sequence[str] = (),
    later: Sequence[str] = (),
) -> list[str]:
    """The queries of ``leg`` (see the module doc); each phrase once."""
    queries = preferred_terrain(leg)
    for group in (leg.avoid, hazards, obstacles):
        queries += [q for q in group if q not in queries]
    if leg.until and leg.until not in queries:
        queries.append(leg.until)
    queries += [q for q in later if q not in queries]
    if passed and passed not in queries:
        queries.append(passed)
    queries += [f for f in fallback if f not in queries]
    queries.append(OTHER)
    return queries


def fallback_terrains(previous: Sequence[str], leg: Leg) -> list[str]:
    """The previous leg's terrains the new ``leg`` neither prefers nor avoids."""
    new = preferred_terrain(leg)
    return [f for f in previous if f not in new and f not in leg.avoid]


def later_landmarks(plan: Plan, leg_index: int) -> list[str]:
    """The landmarks of the legs after ``leg_index``, in order, each once (not its own)."""
    own = plan.legs[leg_index].until
    names: list[str] = []
    for leg in plan.legs[leg_index + 1 :]:
        if leg.until and leg.until != own and leg.until not in names:
            names.append(leg.until)
    return names


def terrain_words(leg: Leg) -> str:
    """The leg's preferred terrain as said ("a or b"), for messages."""
    return " or ".join(leg.terrain) or preferred_terrain(leg)[0]
