"""The embedded rules parser: the gold set, the semantics of the issue, and robustness."""

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from adverbnav.errors import InstructionError
from adverbnav.language.rules import MAX_INSTRUCTION_CHARS, RulesParser
from adverbnav.plan import Plan

GOLD = [
    json.loads(line)
    for line in (Path(__file__).parent / "gold_plans.jsonl").read_text().splitlines()
    if line.strip()
]


@pytest.fixture(scope="module")
def parser():
    return RulesParser()


def _same(a: Plan, b: Plan) -> bool:
    if len(a.legs) != len(b.legs):
        return False
    for x, y in zip(a.legs, b.legs, strict=True):
        if (x.terrain, x.avoid, x.adverb, x.until) != (y.terrain, y.avoid, y.adverb, y.until):
            return False
        if abs(x.speed - y.speed) > 0.01:
            return False
    return True


def test_gold_set_is_large_enough():
    assert len(GOLD) >= 80


def test_gold_set_exact_accuracy(parser):
    wrong = [
        g["text"] for g in GOLD if not _same(parser.parse(g["text"]), Plan.from_dict(g["plan"]))
    ]
    assert len(wrong) <= 0.05 * len(GOLD), wrong


def test_paper_example(parser):
    plan = parser.parse(
        "Start briskly on the asphalt road. When you pass the parked car, slow down. "
        "After the animal sculpture take the sandy road."
    )
    assert [(leg.terrain, leg.speed, leg.until) for leg in plan.legs] == [
        (["asphalt road"], 3.0, "parked car"),
        (["asphalt road"], 1.5, "animal sculpture"),
        (["sandy road"], 1.5, None),
    ]
    assert plan.legs[2].adverb is None


def test_carry_over_of_avoid_and_speed(parser):
    plan = parser.parse(
        "Drive slowly on the dirt road and avoid the mud until the red barn, then take the grass."
    )
    assert plan.legs[1].avoid == ["mud"]
    assert plan.legs[1].speed == 1.5
    assert plan.legs[1].terrain == ["grass"]


def test_stop_at_makes_the_last_until(parser):
    for text in (
        "Drive on the grass and stop at the blue tent.",
        "Drive on the grass and stop when you reach the blue tent.",
        "Drive on the grass until the blue tent, and stop.",
    ):
        plan = parser.parse(text)
        assert len(plan.legs) == 1 and plan.legs[-1].until == "blue tent", text


def test_descriptive_past_is_not_a_trigger(parser):
    plan = parser.parse("Drive slowly on the gravel road past the old well.")
    assert len(plan.legs) == 1 and plan.legs[0].until is None


def test_alternatives_keep_their_order(parser):
    plan = parser.parse("Take the asphalt road, or the gravel shoulder if it is blocked.")
    assert plan.legs[0].terrain == ["asphalt road", "gravel shoulder"]


def test_open_vocabulary_terrain(parser):
    assert parser.parse("go on the smooth dirt road").legs[0].terrain == ["smooth dirt road"]
    assert parser.parse("drive across the field of grass").legs[0].terrain == ["field of grass"]


@pytest.mark.parametrize("text", ["", "   ", "hello there", "stop", "go", "?!?", "the"])
def test_nothing_actionable_is_an_instruction_error(parser, text):
    with pytest.raises(InstructionError):
        parser.parse(text)


def test_too_long_is_an_instruction_error(parser):
    with pytest.raises(InstructionError, match="characters"):
        parser.parse("go slowly " * (MAX_INSTRUCTION_CHARS // 5))


def test_non_text_is_an_instruction_error(parser):
    with pytest.raises(InstructionError):
        parser.parse(None)  # type: ignore[arg-type]


_WORDS = st.sampled_from(
    [
        "go",
        "drive",
        "slowly",
        "fast",
        "very",
        "until",
        "when",
        "after",
        "at",
        "on",
        "the",
        "road",
        "grass",
        "sandy",
        "parked",
        "car",
        "stop",
        "avoid",
        "don't",
        "or",
        "and",
        "then",
        ",",
        ".",
        "2",
        "m/s",
        "km/h",
        "two",
        "point",
        "five",
        "slow",
        "down",
        "speed",
        "up",
        "past",
        "red",
        "barn",
        "take",
    ]
)


@settings(max_examples=300, deadline=None)
@given(st.lists(_WORDS, max_size=40).map(" ".join))
def test_any_word_salad_gives_a_plan_or_instruction_error(text):
    _check_contract(text)


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=400))
def test_any_unicode_gives_a_plan_or_instruction_error(text):
    _check_contract(text)


@settings(max_examples=20, deadline=None)
@given(st.text(min_size=1000, max_size=MAX_INSTRUCTION_CHARS))
def test_long_text_gives_a_plan_or_instruction_error(text):
    _check_contract(text)


_PARSER = RulesParser()


def _check_contract(text: str) -> None:
    try:
        plan = _PARSER.parse(text)
    except InstructionError as exc:
        assert str(exc)
        return
    assert isinstance(plan, Plan)
    assert Plan.from_json(plan.to_json()) == plan


def test_turn_after_a_place_is_the_verb_and_a_turn_alone_stays_a_landmark(parser):
    plan = parser.parse("drive on the asphalt road, at the barn turn left onto the gravel road")
    assert plan.legs[0].until == "barn"
    assert plan.legs[1].turn == "left" and plan.legs[1].terrain == ["gravel road"]
    assert parser.parse("stop at the sharp turn").legs[-1].until == "sharp turn"
