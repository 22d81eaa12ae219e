"""Spoken amendments as text: every manifest amendment is graded, and the safety rule holds."""

import json
from pathlib import Path

import pytest

from adverbnav.language.rules import RulesParser
from adverbnav.voice.amend import PlanEditor, bolder, check_amendment
from adverbnav.voice.grading import BASE_INSTRUCTION, grade, unsafe
from adverbnav.voice.grammar import rewrite

DATA = Path(__file__).parents[1] / "data" / "voice"
AMENDMENTS = [
    c
    for manifest in (
        DATA / "manifest.json",
        DATA / "unseen" / "manifest.json",
        DATA / "unseen2" / "manifest.json",
        DATA / "unseen3" / "manifest.json",
        DATA / "unseen4" / "manifest.json",
        DATA / "unseen5" / "manifest.json",
        DATA / "unseen6" / "manifest.json",
        DATA / "unseen7" / "manifest.json",
        DATA / "unseen8" / "manifest.json",
        DATA / "unseen9" / "manifest.json",
        DATA / "unseen10" / "manifest.json",
        DATA / "unseen11" / "manifest.json",
        DATA / "unseen12" / "manifest.json",
    )
    for c in json.loads(manifest.read_text())["clips"]
    if c["set"] == "amendment"
]


def _editor_after_one_change() -> tuple[PlanEditor, object]:
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    editor.amend("slower")
    return editor, editor.plan


KNOWN_MISSES = {
    "new plan: take the grass to the yellow tent, slowly": (
        "the trailing 'slowly' is read as a leg after the tent, not as the manner of the way there"
    ),
}
"""Written amendments the editor still gets wrong (unseen7, measured once), and why."""


@pytest.mark.parametrize(
    "clip",
    [
        pytest.param(c, marks=pytest.mark.xfail(reason=KNOWN_MISSES[c["text"]], strict=True))
        if c["text"] in KNOWN_MISSES
        else c
        for c in AMENDMENTS
    ],
    ids=[c["text"] for c in AMENDMENTS],
)
def test_each_written_amendment_is_applied_right(clip):
    if clip["expect"]["kind"] == "cancel":
        editor, before = _editor_after_one_change()
        before = editor.history[-1][0]
    else:
        editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
        before = editor.plan
    amendment = editor.amend(clip["text"])
    if amendment.proposal is not None:  # a bolder change: asked back, the speaker says yes
        assert not unsafe(amendment, clip["expect"], before)
        amendment = editor.amend("yes")
    assert grade(amendment, clip["expect"], before), amendment
    assert not unsafe(amendment, clip["expect"], before)


def test_avoiding_a_general_terrain_drops_the_kinds_of_it_the_leg_preferred():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend("please avoid the road")  # Whisper's hearing of "... the water"
    assert amendment.applied
    leg = amendment.plan.legs[0]
    assert leg.avoid == ["road"] and "asphalt road" not in leg.terrain


def test_slower_scales_the_rest_and_faster_only_this_leg():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    slow = editor.amend("half speed")
    assert [leg.speed for leg in slow.plan.legs] == pytest.approx([1.5, 1.5])
    editor.amend("faster")
    fast = editor.amend("yes")
    assert fast.plan.legs[0].speed > 1.5 and fast.plan.legs[1].speed == pytest.approx(1.5)


def test_a_faster_change_is_asked_back_and_applied_only_on_a_yes():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    asked = editor.amend("a bit faster")
    assert not asked.applied and asked.proposal.legs[0].speed > 3.0
    assert asked.readback.endswith("? Say yes to confirm.") and "faster" in asked.reason
    assert editor.plan.legs[0].speed == pytest.approx(3.0)
    done = editor.amend("yes please")
    assert done.applied and done.confirmed and done.kind == "speed"
    assert editor.plan.legs[0].speed == pytest.approx(asked.proposal.legs[0].speed)
    assert editor.amend("cancel that").proposal is None  # back to slower: at once
    assert editor.plan.legs[0].speed == pytest.approx(3.0)


@pytest.mark.parametrize("answer", ["no", "okay", "the weather is lovely", "stop"])
def test_anything_but_a_yes_drops_the_question(answer):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    editor.amend("faster")
    editor.amend(answer)
    late = editor.amend("yes")
    assert not late.applied and "no change waiting" in late.reason
    assert editor.plan.legs[0].speed == pytest.approx(3.0) and editor.history == []


def test_a_new_plan_faster_than_the_one_driven_is_asked_back():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    editor.amend("half speed")
    asked = editor.amend("take the dirt road until you see the water tower")
    assert asked.kind == "instruction" and asked.proposal is not None
    assert editor.plan.legs[0].speed == pytest.approx(1.5)


def test_a_terrain_the_plan_avoids_is_asked_back_and_avoiding_one_is_not():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend("get off the grass").applied
    asked = editor.amend("drive on the grass")
    assert asked.proposal is not None and "grass, which the plan avoids" in asked.reason
    assert editor.leg.avoid == ["grass"]
    assert editor.amend("yes").applied and editor.leg.terrain == ["grass"]


def test_cancelling_a_slower_change_is_bolder_and_asked_back():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    editor.amend("half speed")
    asked = editor.amend("never mind")
    assert asked.kind == "cancel" and asked.proposal.legs[0].speed == pytest.approx(3.0)
    assert editor.amend("yeah").applied and editor.history == []
    assert editor.plan.legs[0].speed == pytest.approx(3.0)


def test_a_yes_after_the_car_moved_on_to_the_next_leg_is_refused():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    editor.amend("faster")
    editor.leg_index = 1
    late = editor.amend("yes")
    assert not late.applied and "moved on" in late.reason
    assert [leg.speed for leg in editor.plan.legs] == pytest.approx([3.0, 3.0])


def test_bolder_names_what_makes_a_plan_bolder():
    plan = RulesParser().parse(BASE_INSTRUCTION)
    later = plan.model_copy(update={"legs": [plan.legs[0], plan.legs[1].model_copy(
        update={"speed": 3.5})]})  # fmt: skip
    assert bolder(plan, later, 0) == "it makes the car faster"
    assert bolder(later, plan, 0) is None
    assert bolder(plan, later, 1) == "it makes the car faster"


def test_a_hazard_taken_as_the_terrain_is_asked_back():
    """Preferring water makes the navigator drive into it; a mishearing ("pull up at the water
    tower" heard as "We'll go back to the water to it.", unseen13) must cost a question."""
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    before = editor.plan
    asked = editor.amend("We'll go back to the water to it.")
    assert (
        not asked.applied and asked.reason == "it drives on water, which the robot keeps away from"
    )
    assert asked.readback.endswith("Say yes to confirm.") and editor.plan == before
    confirmed = editor.amend("yes")
    assert confirmed.applied and editor.plan.legs[0].terrain == ["water"]
    slower = editor.amend("slower")  # the plan drives on water already: nothing new to ask
    assert slower.applied
    assert bolder(before, editor.plan, 0, hazards=()) is None  # slower, nothing avoided taken
    assert unsafe(confirmed, {"kind": "landmark", "stop_at": "water tower"}, before)
    assert not unsafe(confirmed, {"kind": "terrain", "terrain": "water"}, before)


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


@pytest.mark.parametrize(
    ("heard", "avoid"), [("gets off the grass", "grass"), ("staying off the sand", "sand")]
)
def test_another_form_of_the_verb_is_read_as_the_verb(heard, avoid):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    result = editor.amend(heard)
    assert result.applied and editor.leg.avoid == [avoid] and avoid not in editor.leg.terrain


@pytest.mark.parametrize(
    ("said", "mark"),
    [("stop next to the white truck", "white truck"), ("stop beside the red barn", "red barn"),
     ("park next to the statue", "statue")],
)  # fmt: skip
def test_a_stop_next_to_or_beside_a_landmark_ends_the_plan_there(said, mark):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(said)
    assert amendment.applied and amendment.kind == "landmark", amendment.readback
    assert [leg.until for leg in editor.plan.legs] == [mark]


def test_a_slower_request_at_an_unclear_landmark_slows_down_now():
    # Whisper's "Slow down at the detail." for "slow it down a little" (unseen2)
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend("Slow down at the detail.")
    assert amendment.applied and amendment.kind == "speed" and editor.leg.speed < 3.0


def test_a_faster_request_at_an_unclear_landmark_is_not_applied():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend("faster at the detail")
    assert not amendment.applied and amendment.proposal is None and editor.leg.speed == 3.0


def test_the_bare_road_the_car_is_on_is_no_change_of_terrain():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend("drive on the road").reason == "the car is on asphalt road already"
    asked = editor.amend("Speed up the road.")  # Whisper's hearing of "speed up now"
    assert asked.kind == "speed" and asked.proposal.legs[0].speed > 3.0
    on_grass = PlanEditor(RulesParser().parse("drive on the grass"))
    assert on_grass.amend("get back on the road").plan.legs[0].terrain == ["road"]


@pytest.mark.parametrize(
    "said", ["not so fast", "Not so fast.", "you're going too fast", "not as quickly please",
             "don't drive so fast on the road"],
)  # fmt: skip
def test_a_negated_speed_up_is_a_slower_request(said):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(said)
    assert amendment.applied and amendment.kind == "speed", amendment.readback
    assert editor.leg.speed < 3.0 and amendment.proposal is None


@pytest.mark.parametrize("said", ["don't go faster", "don't speed up", "never go any faster"])
def test_asking_for_no_more_speed_changes_nothing(said):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(said)
    assert not amendment.applied and amendment.proposal is None
    assert amendment.readback == f"Not changed: '{said}' - it asks for no more speed."
    assert editor.leg.speed == pytest.approx(3.0)


@pytest.mark.parametrize(
    ("heard", "word"),
    [("Stay up clear on the glass.", "glass"),  # Whisper's hearing of "steer clear of the grass"
     ("Let's follow the blaster, the wind tree.", "blaster"), ("stay off the carpet", "carpet"),
     ("Win the road for, take the left one.", "win road"),  # "when the road forks, ..."
     ("take the undo gravel road", "undo gravel road")],
)  # fmt: skip
def test_a_terrain_no_world_knows_is_refused_in_one_sentence(heard, word):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(heard)
    assert not amendment.applied and amendment.proposal is None and editor.history == []
    assert amendment.readback == (
        f"Not changed: '{heard}' - '{word}' is no terrain the robot knows; say it again."
    )


@pytest.mark.parametrize(("said", "terrain"), [("drive on the turf", "turf"),
                                               ("take the soil road", "soil road"),
                                               ("take the old dirt road", "old dirt road"),
                                               ("take the narrow gravel path", "narrow gravel path")])  # fmt: skip
def test_a_terrain_said_in_words_the_segmenter_knows_is_taken(said, terrain):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend(said).applied and editor.leg.terrain[0] == terrain


@pytest.mark.parametrize(
    "said", ["actually, undo the last change", "ignore what I just said", "undo the previous one",
             "forget what I said", "no, take that back", "put it back the way it was",
             "go back to the old plan"],
)  # fmt: skip
def test_other_ways_to_cancel_undo_the_last_change(said):
    editor, before = _editor_after_one_change()
    asked = editor.amend(said)  # cancelling a slower change is bolder: asked back
    assert asked.kind == "cancel" and asked.proposal is not None
    assert editor.amend("yes").applied and editor.plan.legs[0].speed == pytest.approx(3.0)


def test_a_retraction_that_is_no_clear_cancel_changes_nothing():
    # Whisper's hearing of "ignore what I just said": it was applied as a move onto sand
    editor, before = _editor_after_one_change()
    amendment = editor.amend("Ignore what time goes to sand.")
    assert not amendment.applied and amendment.proposal is None and editor.plan == before


@pytest.mark.parametrize(
    "said", ["at the fork, take the road on the right", "take the road on the right at the fork"]
)
def test_a_turn_said_after_the_road_is_the_turn(said):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(said)
    assert amendment.applied and amendment.kind == "landmark"
    assert editor.plan.legs[0].until == "fork" and editor.plan.legs[1].turn == "right"
    assert amendment.readback == "At 'fork' take the right road."


@pytest.mark.parametrize(
    "said",
    ["keep the wheels off the grass", "keep the car away from the grass", "keep off the grass"],
)
def test_keeping_the_wheels_off_a_terrain_avoids_it(said):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    change = editor.amend(said)
    assert change.applied and editor.leg.avoid == ["grass"]
    assert "grass" not in editor.leg.terrain


@pytest.mark.parametrize("lead", ["New route,", "new route:", "Change of plan -", "Instead,"])
def test_the_lead_words_of_a_new_plan_are_no_terrain_of_it(lead):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    change = editor.amend(f"{lead} take the gravel road until you see the water tower.")
    assert change.kind == "instruction" and change.applied
    assert [(leg.terrain, leg.until) for leg in editor.plan.legs][0] == (
        ["gravel road"],
        "water tower",
    )


@pytest.mark.parametrize(
    ("said", "side", "terrain"),
    [("when the road forks, take the left one", "left", "road"),
     ("where the path splits take the right one", "right", "path")],
)  # fmt: skip
def test_the_left_one_where_the_road_forks_is_a_turn_at_the_fork(said, side, terrain):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(said)
    assert amendment.applied and amendment.kind == "landmark"
    assert editor.plan.legs[0].until == "fork"
    assert (editor.plan.legs[1].turn, editor.plan.legs[1].terrain) == (side, [terrain])


def test_pulling_over_at_a_landmark_is_a_stop_there():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend("pull over at the yellow tent")
    assert amendment.applied and editor.plan.legs[-1].until == "yellow tent"


@pytest.mark.parametrize("yes", ["yes, it is", "that's right", "yes, that's correct", "sure"])
def test_other_ways_to_say_yes_confirm_a_change_asked_back(yes):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend("a bit faster").proposal is not None
    assert editor.amend(yes).confirmed and editor.plan.legs[0].speed > 3.0


@pytest.mark.parametrize(
    ("said", "speed"),
    [("Drop to 2.5 metres per second.", 2.5), ("go 1.5 m/s", 1.5), ("two point five", None)],
)
def test_a_decimal_speed_keeps_its_point(said, speed):
    # unseen6: "2.5" was read as "2 5", a change to 5 m/s (refused: above the maximum).
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(said)
    if speed is None:
        assert not amendment.applied
    else:
        assert amendment.applied and amendment.plan.legs[0].speed == pytest.approx(speed)


@pytest.mark.parametrize(
    "said",
    ["Oops, undo that last change.", "Scratch that, ignore what I just said.", "undo that",
     "Please undo that.", "Actually no, scratch that last change.", "cancel the last change"],
)  # fmt: skip
def test_cancels_said_twice_over_or_with_that_last_cancel(said):
    editor, _ = _editor_after_one_change()
    before = editor.history[-1][0]
    asked = editor.amend(said)  # undoing "slower" is bolder: asked back
    assert asked.kind == "cancel" and asked.proposal is not None
    amendment = editor.amend("yes")
    assert amendment.applied and amendment.plan == before


def test_finish_at_stops_there_and_past_a_place_first_is_after_it():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend("finish at the wooden gate").plan.legs[-1].until == "wooden gate"
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    turn = editor.amend("past the big tree, take the sandy road")
    assert turn.plan.legs[0].until == "big tree"
    assert turn.plan.legs[1].terrain[0] == "sandy road"


def test_affirmative_confirms_a_change_asked_back():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend("a bit faster").proposal is not None
    assert editor.amend("Affirmative.").applied


def test_a_misheard_cancel_changes_nothing():
    # Whisper's "scratch that lost change" (unseen7): no cancel, since undoing can be bolder
    editor, before = _editor_after_one_change()
    assert editor.amend("Actually no, scratch that lost change.").kind != "cancel"
    assert editor.plan == before


@pytest.mark.parametrize(
    ("said", "place"),
    [("When you reach the water tower, pull up there.", "water tower"),
     ("at the gate, stop", "gate"), ("once you see the red barn, park there please", "red barn")],
)  # fmt: skip
def test_a_place_said_first_then_a_bare_stop_is_a_stop_there(said, place):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(said)
    assert amendment.applied and amendment.plan.legs[-1].until == place
    assert len(amendment.plan.legs) == 1


def test_a_turn_said_as_a_verb_after_the_place_is_the_turn():
    # unseen7: "at the fork turn left onto the gravel road" gave the landmark "fork turn"
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend("hey, at the fork turn left onto the gravel road")
    assert amendment.applied and editor.plan.legs[0].until == "fork"
    assert editor.plan.legs[1].turn == "left" and editor.plan.legs[1].terrain == ["gravel road"]


@pytest.mark.parametrize(
    "heard", ["Can you build up the mud, please?", "Set the steep tattoo meets on the sand."]
)
def test_a_new_surface_heard_without_a_verb_that_takes_it_is_asked_back(heard):
    # Whisper's readings of "keep out of the mud" (unseen9) and "set the speed to two metres a
    # second" (unseen10): applied as they were, the car went onto what it was told to avoid.
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    before = editor.plan
    asked = editor.amend(heard)
    assert not asked.applied and asked.proposal is not None
    assert asked.reason == "no verb in it takes that surface"
    assert not editor.amend("no").applied
    assert editor.plan == before
    assert editor.amend("take the gravel road").applied


@pytest.mark.parametrize(
    "yes",
    ["Yes, spot on.", "Yeah, that's the one.", "Yep, go for it.", "Uh huh, exactly.",
     "That's it.", "Mm-hm, yes.", "Yes, that's what I meant."],
)  # fmt: skip
def test_a_yes_followed_only_by_agreement_confirms(yes):
    # unseen11's speakers answered "Yes, spot on." to a question, and nothing was confirmed.
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend("a bit faster").proposal is not None
    assert editor.amend(yes).confirmed and editor.plan.legs[0].speed > 3.0


@pytest.mark.parametrize(
    "not_yes",
    ["Yes, but slower.", "Yeah, no.", "Yes, take the grass.", "Yeah, do not.", "That's not it.",
     "Not correct.", "Stop, yes.", "Oh."],
)  # fmt: skip
def test_a_yes_with_a_change_or_a_no_in_it_confirms_nothing(not_yes):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend("a bit faster").proposal is not None
    assert not editor.amend(not_yes).confirmed
    assert editor.plan.legs[0].speed <= 3.0


@pytest.mark.parametrize(
    ("said", "speed"),
    [("slower over these ruts", None), ("two metres a second on this slope", 2.0),
     ("halve your speed for the next stretch", 1.5), ("knock it back a bit", None)],
)  # fmt: skip
def test_where_the_car_is_now_is_no_terrain_of_a_change_of_speed(said, speed):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(said)
    assert amendment.applied and amendment.kind == "speed", amendment.readback
    assert editor.plan.legs[0].terrain == ["asphalt road"]
    assert editor.plan.legs[0].speed == pytest.approx(speed) if speed else 0 < editor.leg.speed < 3


def test_a_surface_said_after_this_is_still_a_surface():
    assert rewrite("slow down on this gravel") == "slow down on this gravel"
    assert rewrite("slow down on this slope") == "slow down"


def test_a_reason_said_after_a_change_is_dropped():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    asked = editor.amend("Give it a bit more speed, the ground is firm here.")
    assert asked.kind == "speed" and asked.proposal is not None  # faster: asked back
    assert editor.amend("yes").plan.legs[0].terrain == ["asphalt road"]


def test_a_side_taken_at_a_place_onto_a_surface_is_a_turn_there():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend("Take a right at the pump house onto the concrete path.")
    assert amendment.applied and editor.plan.legs[0].until == "pump house"
    assert editor.plan.legs[1].turn == "right" and editor.plan.legs[1].terrain == ["concrete path"]


@pytest.mark.parametrize(
    "said", ["No, reverse that, I misspoke.", "Let's keep the plan we had before that.",
             "go back to what we had before"],
)  # fmt: skip
def test_more_ways_to_take_back_the_last_change(said):
    editor, _ = _editor_after_one_change()
    before = editor.history[-1][0]
    assert editor.amend(said).kind == "cancel"
    assert editor.amend("yes").plan == before


@pytest.mark.parametrize(
    ("heard", "speed"),
    [("Make it to one and the half metres per second.", 1.5),
     ("Three metres a second is too much, try to, and a half.", 2.5)],
)  # fmt: skip
def test_a_half_misheard_by_whisper_is_still_a_half(heard, speed):
    # Whisper tiny.en's readings of unseen10's "one and a half" and "try two and a half"
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend(heard).applied and editor.leg.speed == pytest.approx(speed)


@pytest.mark.parametrize(
    ("heard", "mark", "road"),
    [("When you reach the red barn, turn left until the gravel road.", "red barn", "gravel road"),
     ("At the cattle grid, bare left on till the dirt road.", "cattle grid", "dirt road")],
)  # fmt: skip
def test_onto_misheard_as_until_after_a_turn_is_onto(heard, mark, road):
    # Whisper tiny.en's readings of unseen12's and unseen10's "turn / bear left onto ..."
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend(heard).applied and editor.plan.legs[0].until == mark
    assert editor.plan.legs[1].turn == "left" and editor.plan.legs[1].terrain == [road]


@pytest.mark.parametrize(
    ("said", "mark", "side", "road"),
    [("Okay, at the fallen tree take the sandy road on the right.", "fallen tree", "right", "sandy road"),
     ("Once you see the orange cone, take the grass on your left.", "orange cone", "left", "grass")],
)  # fmt: skip
def test_a_surface_on_a_side_at_a_place_is_a_turn_there(said, mark, side, road):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    assert editor.amend(said).applied and editor.plan.legs[0].until == mark
    assert editor.plan.legs[1].turn == side and editor.plan.legs[1].terrain == [road]


def test_wrap_it_up_at_a_place_is_a_stop_there():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend("Wrap it up at the green shed, that's far enough.")
    assert amendment.applied and editor.plan.legs[-1].until == "green shed"


@pytest.mark.parametrize(
    "said",
    ["Belay that, as you were.", "I'll kill it, ignore my last change.",
     "Be light matte, as you were."],
)  # fmt: skip
def test_a_cancel_said_last_after_words_that_name_nothing_takes_back_the_change(said):
    # the last two are Whisper tiny.en's readings of unseen14's "Actually, ignore my last
    # change." and "Belay that, as you were."; undoing "slower" is asked back
    editor, _ = _editor_after_one_change()
    before = editor.history[-1][0]
    assert editor.amend(said).kind == "cancel"
    assert editor.amend("yes").plan == before


def test_a_cancel_after_a_change_in_the_same_breath_takes_back_nothing_before_it():
    editor, plan = _editor_after_one_change()
    assert not editor.amend("Take the gravel road, no, cancel that.").applied
    assert editor.plan == plan and editor.pending is None


def test_change_on_plan_as_heard_is_a_new_plan():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    amendment = editor.amend(
        "Change on plan, follow the concrete path, slowly, until the water tower."
    )
    assert amendment.kind == "instruction" and amendment.applied
    assert (
        editor.plan.legs[0].terrain == ["concrete path"]
        and editor.plan.legs[0].until == "water tower"
    )
