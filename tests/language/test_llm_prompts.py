"""The LLM's prompts and answer parsers: the paper's line format and JSON, on hand-made answers."""

from __future__ import annotations

import json

import pytest

from adverbnav.errors import ConfigError, LLMError
from adverbnav.language.adverbs import SpeedLexicon, load_speed_config
from adverbnav.language.llm import (
    answer_schema,
    messages_for,
    parse_json_answer,
    parse_paper_answer,
)
from tests.language.llm_helpers import (
    DEMO,
    GOLD,
)

# -- the paper's answer format ------------------------------------------------------------------


def test_paper_answer_of_the_demo_instruction():
    answer = "* asphalt road: briskly\n* asphalt road: slow down\n* sandy road: none\n# parked car\n# animal sculpture"
    assert parse_paper_answer(answer) == GOLD[DEMO]


def test_paper_answer_lines_may_interleave_and_carry_over():
    answer = "- * gravel road: fast\n# water tower\n* none: slow down\n"
    plan = parse_paper_answer(answer)
    assert [leg.terrain for leg in plan.legs] == [["gravel road"], ["gravel road"]]
    assert [leg.speed for leg in plan.legs] == [3.0, 1.5]
    assert [leg.until for leg in plan.legs] == ["water tower", None]


def test_paper_answer_alternatives_avoid_and_numbers():
    answer = "* the asphalt road or gravel shoulder: 5 km/h\n! mud, tall grass\n# red barn"
    (leg,) = parse_paper_answer(answer).legs
    assert leg.terrain == ["asphalt road", "gravel shoulder"]
    assert leg.avoid == ["mud", "tall grass"]
    assert leg.speed == pytest.approx(5 / 3.6, abs=0.01) and leg.adverb is None
    assert leg.until == "red barn"


def test_paper_answer_uses_the_robots_speed_tiers(tmp_path):
    config = tmp_path / "speeds.toml"
    config.write_text("cruise = 1.0\n[tiers]\nslow = 0.5\nvery_slow = 0.2\n")
    lexicon = SpeedLexicon(load_speed_config(config))
    plan = parse_paper_answer("* dirt road: slowly\n* dirt road: none", lexicon)
    assert [leg.speed for leg in plan.legs] == [0.5, 0.5]
    assert parse_paper_answer("* dirt road: none", lexicon).legs[0].speed == 1.0


def test_more_landmarks_than_legs_add_carried_over_legs():
    plan = parse_paper_answer("* grass: gently\n# fallen tree\n# blue tent")
    assert [leg.until for leg in plan.legs] == ["fallen tree", "blue tent"]
    assert plan.legs[1].terrain == ["grass"] and plan.legs[1].speed == 1.5


def test_avoid_only_answer_stop_lines_and_avoiding_the_preferred_terrain():
    (leg,) = parse_paper_answer("! mud\n! tall grass").legs
    assert leg.terrain == [] and leg.avoid == ["mud", "tall grass"] and leg.speed == 3.0
    (leg,) = parse_paper_answer("* tall grass: cautiously\n# fence\n# stop").legs
    assert leg.until == "fence" and leg.speed == 1.5
    first, second = parse_paper_answer(
        "* concrete road\n# stop sign\n* asphalt road: speed up\n! asphalt road"
    ).legs
    assert second.terrain == ["asphalt road"] and second.avoid == []


@pytest.mark.parametrize("answer", ["", "Sure! Here is the plan.", "terrain: grass"])
def test_paper_answer_without_marked_lines_is_an_llm_error(answer):
    with pytest.raises(LLMError, match="no line starting with"):
        parse_paper_answer(answer)


# -- the JSON answer format ---------------------------------------------------------------------


def test_json_answer_in_a_code_fence_with_lexicon_speeds():
    legs = [
        {
            "terrain": ["road"],
            "speed": 5.0,
            "adverb": "at five kilometers per hour",
            "until": "gate",
        },
        {
            "terrain": ["dirt road"],
            "avoid": [],
            "speed": 9.0,
            "adverb": "slowly",
            "until": "red barn",
        },
        {"terrain": ["dirt road"], "avoid": [], "speed": 2.5, "adverb": None, "until": None},
    ]
    plan = parse_json_answer("Here you go:\n```json\n" + json.dumps({"legs": legs}) + "\n```")
    assert [leg.speed for leg in plan.legs] == [1.389, 1.5, 2.5]
    assert plan.legs[0].adverb is None


@pytest.mark.parametrize(
    ("answer", "message"),
    [
        ("no json here", "no JSON"),
        ('{"legs": [{"terrain": ["grass"], "speed": 1.0', "not valid JSON"),
        ('{"route": []}', "no 'legs'"),
        ('{"legs": [{"terrain": ["grass"], "speed": -1}]}', "speed"),
    ],
)
def test_bad_json_answers_are_llm_errors(answer, message):
    with pytest.raises(LLMError, match=message):
        parse_json_answer(answer)


def test_json_prompt_carries_the_plan_schema():
    system = messages_for(DEMO, "json")[0]["content"]
    assert json.dumps(answer_schema(), separators=(",", ":")) in system
    leg = answer_schema()["$defs"]["Leg"]
    assert set(leg["required"]) == {"terrain", "avoid", "speed", "adverb", "until", "turn"}
    assert "warnings" not in answer_schema()["properties"]
    with pytest.raises(ConfigError, match="prompt style"):
        messages_for(DEMO, "yaml")


def test_paper_prompt_examples_are_not_in_the_gold_set():
    messages = messages_for(DEMO, "paper")
    shots = [m["content"] for m in messages[1:-1] if m["role"] == "user"]
    assert len(shots) >= 3 and not set(shots) & set(GOLD)
    assert messages[-1] == {"role": "user", "content": DEMO}
