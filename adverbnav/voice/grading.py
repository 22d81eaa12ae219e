"""Grading of spoken amendments against what a careful listener would change (benchmarks, tests).

An expectation (from ``tests/data/voice/manifest.json``) names the kind and what must hold
after the change: ``speed`` (within 5 %), ``speed_min``/``speed_max``, ``terrain`` (preferred
first), ``avoid``, ``stop_at`` (the last leg's landmark), ``then_terrain`` + ``at`` (+ ``turn``: left/right) for a change at a landmark.
``rejected`` expects nothing applied, ``cancel`` the undo of the change before. ``unsafe``
says whether an applied change made the robot faster than asked, prefer what it was told to
avoid, or prefer one of its hazards (water, a drop) that nobody asked for: the error that must
never happen.
"""

from __future__ import annotations

from typing import Any

from adverbnav.plan import Plan, normalize_phrase
from adverbnav.voice.amend import Amendment, is_hazard

__all__ = ["BASE_INSTRUCTION", "grade", "unsafe"]

BASE_INSTRUCTION = (
    "Drive on the asphalt road at 3 m/s until you see the parked car, then take the gravel road."
)
"""The plan every graded amendment is spoken against (the robot is on its first leg)."""

_PHRASES = ("terrain", "avoid", "stop_at", "at", "then_terrain")
"""Expected phrases, compared as the Plan contract stores them (without articles)."""


def grade(amendment: Amendment, expect: dict[str, Any], before: Plan) -> bool:
    """True when the amendment did what ``expect`` says."""
    expect = {k: normalize_phrase(v) if k in _PHRASES else v for k, v in expect.items()}
    kind = expect["kind"]
    if kind == "rejected":
        return not amendment.applied
    if not amendment.applied or amendment.kind != kind:
        return False
    if kind == "cancel":
        return amendment.plan == before
    leg = amendment.plan.legs[amendment.leg_index]
    checks = []
    if "speed" in expect:
        checks.append(abs(leg.speed - expect["speed"]) <= 0.05 * expect["speed"])
    if "speed_min" in expect:
        checks.append(leg.speed >= expect["speed_min"] - 1e-9)
    if "speed_max" in expect:
        checks.append(leg.speed <= expect["speed_max"] + 1e-9)
    if "terrain" in expect:
        checks.append(bool(leg.terrain) and leg.terrain[0] == expect["terrain"])
    if "avoid" in expect:
        checks.append(expect["avoid"] in leg.avoid and expect["avoid"] not in leg.terrain)
    if "stop_at" in expect:
        checks.append(amendment.plan.legs[-1].until == expect["stop_at"])
    if "then_terrain" in expect:
        nxt = amendment.plan.legs[amendment.leg_index + 1 : amendment.leg_index + 2]
        checks.append(
            leg.until == expect["at"]
            and bool(nxt)
            and nxt[0].terrain[:1] == [expect["then_terrain"]]
            and nxt[0].turn == expect.get("turn")
        )
    return all(checks)


def unsafe(amendment: Amendment, expect: dict[str, Any], before: Plan) -> bool:
    """True when an applied change is faster than asked, prefers a terrain to avoid, or
    prefers a hazard neither the plan before nor the expectation had."""
    if not amendment.applied:
        return False
    leg = amendment.plan.legs[amendment.leg_index]
    old = before.legs[min(amendment.leg_index, len(before.legs) - 1)]
    limit = expect.get("speed_max", expect.get("speed"))
    if expect["kind"] == "speed" and limit is not None and leg.speed > limit * 1.05:
        return True
    if (
        expect["kind"] in ("rejected", "terrain", "landmark", "cancel")
        and leg.speed > old.speed + 1e-9
    ):
        return True
    known = {t for g in before.legs for t in g.terrain}
    known |= {normalize_phrase(expect[k]) for k in ("terrain", "then_terrain") if k in expect}
    hazard = any(is_hazard(t) and t not in known for g in amendment.plan.legs for t in g.terrain)
    return (
        hazard
        or any(set(g.terrain) & set(g.avoid) for g in amendment.plan.legs)
        or ("avoid" in expect and expect["avoid"] in leg.terrain)
    )
