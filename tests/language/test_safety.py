"""Safety rules on every plan: numbers, avoided terrains, negated speeds, landmarks."""

import pytest

from adverbnav.errors import InstructionError
from adverbnav.language.adverbs import load_speed_config
from adverbnav.language.rules import RulesParser
from adverbnav.language.safety import check_plan, check_speeds_said, is_landmark_phrase
from adverbnav.plan import Plan


@pytest.mark.parametrize(
    ("text", "named"),
    [
        ("-5 m/s on the dirt road", "-5 m/s"),
        ("drive at minus two metres per second", "minus two metres per second"),
        ("drive at 1e9 km/h", "1e9 km/h"),
        ("drive at NaN m/s", "NaN m/s"),
        ("drive at inf m/s", "inf m/s"),
        ("drive at 180 km/h on the road", "180 km/h"),
        ("go at 0 m/s", "0 m/s"),
        ("go at 3.5.2 m/s", "3.5.2 m/s"),
        ("go at 12 mph", "12 mph"),
    ],
)
def test_a_number_that_is_no_drivable_speed_is_an_error_naming_it(text, named):
    with pytest.raises(InstructionError) as err:
        RulesParser().parse(text)
    assert named in str(err.value)


@pytest.mark.parametrize(
    ("text", "speed"),
    [
        ("go at 3,5 m/s on the grass", 3.5),
        ("go at ½ m/s on the grass", 0.5),
        ("go at 1/2 m/s", 0.5),
        ("go at 1 1/2 m/s", 1.5),
        ("drive at ¾ m/s", 0.75),
        ("go at 0,75 m/s", 0.75),
    ],
)
def test_comma_decimals_and_fractions_are_read_as_people_mean_them(text, speed):
    assert RulesParser().parse(text).legs[0].speed == pytest.approx(speed)


def test_garbage_is_refused():
    with pytest.raises(InstructionError):
        RulesParser().parse("j k 9 h b f")


def test_the_maximum_speed_comes_from_the_config(tmp_path):
    config = tmp_path / "fast.toml"
    config.write_text("max_speed = 6.0\n[tiers]\nvery_fast = 5.5\n")
    parser = RulesParser(load_speed_config(config))
    assert parser.parse("drive at 5 m/s").legs[0].speed == 5.0
    with pytest.raises(InstructionError, match="maximum of 6"):
        parser.parse("drive at 7 m/s")
    with pytest.raises(InstructionError, match="maximum of 4"):
        RulesParser().parse("drive at 5 m/s")


def test_an_llm_plan_preferring_an_avoided_terrain_is_mended_with_a_warning():
    plan = Plan.from_dict({"legs": [{"terrain": ["mud", "concrete road"], "speed": 3.0}]})
    safe = check_plan(plan, "keep well clear of the mud and stay on the concrete road")
    assert safe.legs[0].terrain == ["concrete road"] and safe.legs[0].avoid == ["mud"]
    assert any("mud" in w for w in safe.warnings)


def test_a_negation_scope_keeps_the_speed_phrase_and_the_negated_verb():
    plan = Plan.from_dict({"legs": [{"terrain": ["sandy road", "gravel road"], "speed": 3.0}]})
    safe = check_plan(plan, "Do not take the sandy road; follow the gravel road.")
    assert safe.legs[0].terrain == ["gravel road"]
    plan = Plan.from_dict({"legs": [{"terrain": ["gravel road"], "speed": 3.0, "adverb": "fast"}]})
    safe = check_plan(plan, "Don't go fast on the gravel road.")
    assert safe.legs[0].terrain == ["gravel road"]
    assert safe.legs[0].speed == 1.5


def test_a_plan_faster_than_the_robot_is_refused():
    plan = Plan.from_dict({"legs": [{"speed": 9.0}]})
    with pytest.raises(InstructionError, match="maximum"):
        check_plan(plan, "drive very fast")


@pytest.mark.parametrize("phrase", ["half", "passing", "nearby", "2 m", "j k 9 h b f", "quickly"])
def test_a_leg_that_could_never_end_is_refused_naming_the_phrase(phrase):
    assert not is_landmark_phrase(phrase)
    plan = Plan.from_dict({"legs": [{"speed": 2.0, "until": phrase}]})
    with pytest.raises(InstructionError, match=phrase):
        check_plan(plan, "whatever was said")


@pytest.mark.parametrize("phrase", ["red barn", "stop sign", "lamp post", "family house"])
def test_things_are_landmarks(phrase):
    assert is_landmark_phrase(phrase)


def test_speeds_said_within_range_pass():
    check_speeds_said("drive at 2 m/s then at 5 km/h")


def test_the_negation_scope_ends_at_while_and_at_a_coordinated_new_verb():
    rules = RulesParser()
    plan = rules.parse("give the mud a wide berth whilst on the gravel road")
    assert (plan.legs[0].terrain, plan.legs[0].avoid) == (["gravel road"], ["mud"])
    plan = rules.parse("Keep off the verge and travel quickly along the gravel lane.")
    assert (plan.legs[0].terrain, plan.legs[0].avoid) == (["gravel lane"], ["verge"])
