"""The reading pass: what people add around an instruction, undone by kind, with notes."""

import pytest

from adverbnav.language.reading import read
from adverbnav.language.rules import RulesParser


@pytest.mark.parametrize(
    ("text", "kept", "dropped"),
    [
        ("take the dirt road, no wait, use the gravel road", "use the gravel road", "dirt"),
        ("drive quickly, or rather moderately, on the sand", "drive moderately", "quickly"),
        ("stop at the barn, scratch that, stop at the tent", "stop at the tent", "barn"),
        ("take the grass, I mean the gravel road, until the barn", "take the gravel road", "grass"),
    ],
)
def test_a_correction_replaces_what_it_corrects(text, kept, dropped):
    reading = read(text, speed_span=RulesParser()._speed_span)
    assert kept in reading.text and dropped not in reading.text
    assert any("correction" in note for note in reading.notes)


def test_hedges_are_dropped_and_noted():
    reading = read("Maybe go on the grass, I think")
    assert "maybe" not in reading.text and "i think" not in reading.text
    assert "ignored 'maybe'" in reading.notes


def test_kind_of_before_a_speed_word_stays_a_softener():
    assert "kind of slowly" in read("go kind of slowly").text


def test_asr_slips_and_list_markers():
    reading = read("1. take the sandy rode at too meters per second\n2. stop at the tent")
    assert "sandy road at two meters per second" in reading.text
    assert "1." not in reading.text
    assert any("'rode' as 'road'" in note for note in reading.notes)


def test_a_dog_robots_name_and_commands():
    parser = RulesParser()
    plan = parser.parse("Rex, heel! Walk slowly along the path and sit at the bench. Good boy.")
    assert [(leg.terrain, leg.speed, leg.until) for leg in plan.legs] == [(["path"], 1.5, "bench")]
    assert any("rex" in w for w in plan.warnings)


def test_avoid_phrasing():
    text = read("give the sand dunes a wide berth and keep well clear of the mud").text
    assert "avoid the sand dunes" in text and "keep clear of the mud" in text
