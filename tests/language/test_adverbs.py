"""Adverbs, relative changes and numbers -> m/s, with tiers from a config file."""

import pytest

from adverbnav.errors import ConfigError
from adverbnav.language.adverbs import SpeedLexicon, load_speed_config, parse_number


@pytest.fixture(scope="module")
def lexicon():
    return SpeedLexicon()


@pytest.mark.parametrize(
    ("text", "speed"),
    [
        ("go very slowly", 0.75),
        ("crawl forward", 0.75),
        ("drive slowly", 1.5),
        ("carefully", 1.5),
        ("cautiously", 1.5),
        ("gently", 1.5),
        ("moderately", 2.0),
        ("at a moderate speed", 2.0),
        ("steadily", 2.0),
        ("quickly", 3.0),
        ("fast", 3.0),
        ("briskly", 3.0),
        ("rapidly", 3.0),
        ("very fast", 4.0),
        ("as fast as possible", 4.0),
        ("slow down", 1.5),
        ("slow down a lot", 0.75),
        ("speed up", 3.0),
        ("at 2 m/s", 2.0),
        ("at 2.5 meters per second", 2.5),
        ("two meters per second", 2.0),
        ("two point five metres per second", 2.5),
        ("one and a half m/s", 1.5),
        ("at 9 km/h", 2.5),
        ("at 5 mph", 2.235),
    ],
)
def test_tiers_and_numbers(lexicon, text, speed):
    assert lexicon.find(text).speed == pytest.approx(speed, abs=1e-3)


def test_relative_changes_follow_the_current_speed(lexicon):
    assert lexicon.find("slow down a bit", current=3.0).speed == 2.0
    assert lexicon.find("faster", current=1.5).speed == 2.0
    assert lexicon.find("much slower", current=3.0).speed == 1.5
    assert lexicon.find("slow down", current=1.5).speed == 0.75


def test_numbers_have_no_adverb_and_words_keep_theirs(lexicon):
    assert lexicon.find("at 2 m/s").adverb is None
    assert lexicon.find("go very slowly").adverb == "very slowly"


def test_no_mention(lexicon):
    assert lexicon.find("take the sandy road") is None
    assert lexicon.find("at 2 o'clock") is None


@pytest.mark.parametrize(
    ("words", "value"), [("seven", 7), ("twenty one", 21), ("zero point five", 0.5), ("3,5", 3.5)]
)
def test_parse_number(words, value):
    assert parse_number(words) == pytest.approx(value)


def test_config_file_changes_tiers(tmp_path):
    toml = tmp_path / "robot.toml"
    toml.write_text(
        'cruise = 1.0\n[tiers]\nslow = 0.5\nvery_slow = 0.2\n[words]\n"like a snail" = "very_slow"\n'
    )
    lex = SpeedLexicon(load_speed_config(toml))
    assert lex.find("slowly").speed == 0.5
    assert lex.find("like a snail").speed == 0.2
    assert lex.config.cruise == 1.0
    yaml_file = tmp_path / "robot.yaml"
    yaml_file.write_text("speed:\n  tiers:\n    fast: 5.0\n    very_fast: 8.0\n")
    assert SpeedLexicon(load_speed_config(yaml_file)).find("quickly").speed == 5.0


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("cruise = 'fast'\n", "cruise"),
        ("speedy = 2\n", "speedy"),
        ("[tiers]\nturbo = 9\n", "turbo"),
        ("[tiers]\nslow = 5\n", "increase"),
        ("cruise = [\n", "cannot be parsed"),
    ],
)
def test_bad_config_names_the_problem(tmp_path, content, message):
    path = tmp_path / "bad.toml"
    path.write_text(content)
    with pytest.raises(ConfigError, match=message):
        load_speed_config(path)


def test_missing_config_file(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_speed_config(tmp_path / "nope.yaml")


@pytest.mark.parametrize(
    "text, speed",
    [("drop your speed to 1 metre per second", 1.0), ("slow down to two metres a second", 2.0),
     ("reduce your speed, 2.5 m/s", 2.5), ("slow down and then 1 m/s", 1.5)],
)  # fmt: skip
def test_a_change_followed_by_the_number_it_goes_to_is_that_number(lexicon, text, speed):
    # unseen9: "drop your speed to one metre per second" was halved to 1.5 m/s, faster than asked.
    assert lexicon.find(text, current=3.0).speed == pytest.approx(speed)
