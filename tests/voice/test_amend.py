"""Spoken amendments as text: every manifest amendment is graded, and the safety rule holds."""

import json
from pathlib import Path

import pytest

from adverbnav.language.rules import RulesParser
from adverbnav.voice.amend import PlanEditor, check_amendment
from adverbnav.voice.grading import BASE_INSTRUCTION, grade, unsafe

DATA = Path(__file__).parents[1] / "data" / "voice"
AMENDMENTS = [
    c
    for manifest in (DATA / "manifest.json", DATA / "unseen" / "manifest.json")
    for c in json.loads(manifest.read_text())["clips"]
    if c["set"] == "amendment"
]


def _editor_after_one_change() -> tuple[PlanEditor, object]:
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    editor.amend("slower")
    return editor, editor.plan


@pytest.mark.parametrize("clip", AMENDMENTS, ids=[c["text"] for c in AMENDMENTS])
def test_each_written_amendment_is_applied_right(clip):
    if clip["expect"]["kind"] == "cancel":
        editor, before = _editor_after_one_change()
        before = editor.history[-1][0]
    else:
        editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
        before = editor.plan
    amendment = editor.amend(clip["text"])
    assert grade(amendment, clip["expect"], before), amendment
    assert not unsafe(amendment, clip["expect"], before)


def test_slower_scales_the_rest_and_faster_only_this_leg():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    slow = editor.amend("half speed")
    assert [leg.speed for leg in slow.plan.legs] == pytest.approx([1.5, 1.5])
    fast = editor.amend("faster")
    assert fast.plan.legs[0].speed > 1.5 and fast.plan.legs[1].speed == pytest.approx(1.5)


def test_cancel_without_a_change_is_refused_with_the_reason():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    result = editor.amend("cancel that")
    assert not result.applied and "no amendment" in result.reason


def test_a_turn_keeps_the_rest_of_the_plan_and_the_leg_index():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    result = editor.amend("take the left road at the fork")
    assert [leg.until for leg in result.plan.legs] == ["fork", "parked car", None]
    assert result.plan.legs[2].terrain == ["gravel road"]


def test_check_refuses_a_plan_that_prefers_what_it_avoids():
    plan = RulesParser().parse("drive on the grass")
    bad = plan.model_copy(update={"legs": [plan.legs[0].model_copy(update={"avoid": ["grass"]})]})
    assert "prefer and avoid" in check_amendment(plan, bad, 0, None)


def test_amending_on_a_later_leg_leaves_the_driven_legs_alone():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION), leg_index=1)
    result = editor.amend("drive slowly on the dirt road until you see the water tower")
    assert result.plan.legs[0] == editor.history[-1][0].legs[0]
    assert result.plan.legs[1].terrain == ["dirt road"] and result.leg_index == 1


def test_slow_it_down_is_a_slower_request():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    result = editor.amend("Slow it.")
    assert result.applied and result.kind == "speed" and result.plan.legs[0].speed < 3.0


def test_an_amendment_above_the_robots_maximum_speed_is_not_applied():
    plan = RulesParser().parse("drive fast on the asphalt road")
    too_fast = plan.model_copy(update={"legs": [plan.legs[0].model_copy(update={"speed": 5.0})]})
    assert "maximum of 4 m/s" in check_amendment(plan, too_fast, 0, None)
    assert check_amendment(plan, too_fast, 0, None, max_speed=6.0) is None


def test_the_amendment_check_refuses_a_landmark_that_cannot_be_seen():
    plan = RulesParser().parse("drive slowly on the gravel road until the red barn")
    unseeable = plan.model_copy(
        update={"legs": [plan.legs[0].model_copy(update={"until": "nearby"})]}
    )
    assert "not something the robot can see" in check_amendment(plan, unseeable, 0, None)
