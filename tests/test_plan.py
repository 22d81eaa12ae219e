"""The Plan contract: validation, JSON round trip, errors that name the field."""

import json

import pytest

from adverbnav.errors import PlanError
from adverbnav.plan import Leg, Plan

EXAMPLE = {
    "legs": [
        {
            "terrain": ["asphalt road"],
            "avoid": [],
            "speed": 3.0,
            "adverb": "briskly",
            "until": "parked car",
        },
        {
            "terrain": ["asphalt road"],
            "avoid": [],
            "speed": 1.5,
            "adverb": "slowly",
            "until": "animal sculpture",
        },
        {"terrain": ["sandy road"], "avoid": [], "speed": 1.5, "adverb": None, "until": None},
    ]
}


def test_design_example_round_trips_through_json():
    plan = Plan.from_dict(EXAMPLE)
    written = json.loads(plan.to_json())
    assert written == {
        "legs": [{**leg, "turn": None} for leg in EXAMPLE["legs"]],
        "warnings": [],
    }
    assert Plan.from_json(plan.to_json()) == plan


def test_turn_and_warnings_are_part_of_the_contract():
    plan = Plan.from_dict(
        {"legs": [{"speed": 2.0, "until": "red barn", "turn": "left"}], "warnings": ["w"]}
    )
    assert plan.legs[0].turn == "left"
    assert "keeping left at the next fork" in plan.readback()
    assert "Note: w" in plan.readback()
    with pytest.raises(PlanError, match="turn"):
        Plan.from_dict({"legs": [{"speed": 2.0, "turn": "up"}]})


def test_phrases_are_lower_cased_without_articles():
    leg = Leg(terrain=["The Asphalt Road", "a Gravel  Shoulder"], speed=2.0, until="An Old Barn")
    assert leg.terrain == ["asphalt road", "gravel shoulder"]
    assert leg.until == "old barn"


@pytest.mark.parametrize(
    ("data", "field"),
    [
        ({"legs": []}, "legs"),
        ({"legs": [{"speed": 0}]}, "legs.0.speed"),
        ({"legs": [{"speed": 1.0, "colour": "red"}]}, "legs.0.colour"),
        ({"legs": [{"speed": 1.0, "terrain": [""]}]}, "legs.0.terrain"),
        ({"legs": [{"speed": float("nan")}]}, "legs.0.speed"),
        ({"legs": [{"speed": 1.0}, {"speed": "fast"}]}, "legs.1.speed"),
    ],
)
def test_invalid_plans_name_the_field(data, field):
    with pytest.raises(PlanError, match=f"'{field}'"):
        Plan.from_dict(data)


def test_bad_json_is_a_plan_error():
    with pytest.raises(PlanError, match="not valid JSON"):
        Plan.from_json("{legs: [")


def test_readback_reads_like_the_issue():
    text = Plan.from_dict(EXAMPLE).readback()
    assert (
        text.splitlines()[0]
        == "Leg 1: asphalt road at 3.0 m/s (briskly) until you see 'parked car'"
    )
    assert text.splitlines()[-1] == "Then keep going."


def test_schema_describes_the_contract():
    schema = Plan.json_schema()
    leg = schema["$defs"]["Leg"]["properties"]
    assert set(leg) == {"terrain", "avoid", "speed", "adverb", "until", "turn"}
    assert "warnings" in schema["properties"]
