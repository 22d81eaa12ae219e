"""The second reading of Whisper's text: near misses back to amendment phrases, nothing else."""

import json
from pathlib import Path

import pytest

from adverbnav.language.rules import RulesParser
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.grading import BASE_INSTRUCTION
from adverbnav.voice.reread import PHRASES, reread

DATA = Path(__file__).parents[1] / "data" / "voice"
TEXTS = [
    c["text"]
    for manifest in (DATA / "manifest.json", DATA / "unseen" / "manifest.json")
    for c in json.loads(manifest.read_text())["clips"]
]


@pytest.mark.parametrize(
    ("heard", "meant"),
    [
        ("Much lower, please.", "much slower please"),
        ("Take the dirt log instead.", "take the dirt road instead"),
        ("Take the left road and the forward.", "take the left road at the fork"),
        ("Eat off a bit.", "ease off a bit"),  # unseen3, "ease off a bit"
    ],
)
def test_a_near_miss_is_read_as_the_phrase_it_sounds_like(heard, meant):
    assert reread(heard) == meant


@pytest.mark.parametrize("text", TEXTS)
def test_what_was_said_right_is_left_as_it_was(text):
    assert reread(text) == text


def test_no_phrase_it_reads_in_asks_for_more_speed():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    for phrase in PHRASES:
        mention = editor.lexicon.find(phrase, current=editor.leg.speed)
        assert mention is None or mention.speed <= editor.leg.speed, phrase
