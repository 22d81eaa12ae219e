"""The whole listener with Whisper: spoken amendments change the plan, false stops are released."""

import json
from pathlib import Path

import pytest
import soundfile as sf

from adverbnav.language.rules import RulesParser
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.feed import CHUNK_S, AudioSchedule, SaidClip
from adverbnav.voice.grading import BASE_INSTRUCTION
from adverbnav.voice.listener import Listener

DATA = Path(__file__).parents[1] / "data" / "voice"
CLIPS = {c["file"]: c for c in json.loads((DATA / "manifest.json").read_text())["clips"]}

pytestmark = pytest.mark.slow


def _hear(name: str, seed: int = 0, then: str | None = None):
    """Say ``name`` at 0.5 s (and ``then`` 3 s later); the hits, results, events, editor."""
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    listener = Listener(editor)
    said = [(0.5, name)] + ([(3.5, then)] if then else [])
    clips = [SaidClip(t, Path(n), sf.read(str(DATA / n), dtype="float32")[0]) for t, n in said]
    schedule = AudioSchedule(clips, seed=seed, noise_rms=0.005)
    end = said[-1][0] + CLIPS[said[-1][1]]["speech_end_s"]
    hits = []
    steps = int(round((end + 1.0) / CHUNK_S))
    for i in range(steps):
        hits += listener.feed(schedule.chunk(i * CHUNK_S, (i + 1) * CHUNK_S), (i + 1) * CHUNK_S)
    listener.flush(steps * CHUNK_S)
    results = listener.due(end + 120.0)
    listener.close()
    return hits, results, listener.events, editor


def test_a_spoken_change_of_terrain_is_applied_with_its_times():
    hits, results, events, editor = _hear("amend_16.wav")  # "stay off the sand"
    assert hits == [] and len(results) == 1
    assert results[0].action == "amend" and editor.leg.avoid == ["sand"]
    heard = [e for e in events if e.kind == "utterance"][0]
    assert heard.channel == "whisper" and heard.speech_end is not None
    assert heard.t == pytest.approx(heard.speech_end + heard.processing_s)


def test_a_spoken_stop_is_heard_by_both_channels_and_stays_a_stop():
    hits, results, _, editor = _hear("stop_00.wav", seed=3)
    assert len(hits) == 1 and results[0].action == "stop"
    assert editor.history == []


def test_talk_that_says_nothing_to_do_changes_nothing():
    _, results, _, editor = _hear("amend_27.wav")  # "the weather is lovely today"
    assert results and results[0].action == "none" and editor.history == []


def test_a_spoken_faster_is_asked_back_and_a_spoken_yes_applies_it():
    hits, results, events, editor = _hear("amend_08.wav", then="confirm_00.wav")  # faster, yes
    held = bool(hits)  # this "faster" is spotted as a stop: the yes also releases the brake
    assert [r.action for r in results] == ["ask", "release" if held else "amend"], results
    assert results[0].amendment.readback.endswith("Say yes to confirm.")
    assert results[1].amendment.confirmed and editor.leg.speed > 3.0
    assert [e.action for e in events if e.kind == "utterance"] == [r.action for r in results]


def test_a_spoken_faster_without_a_yes_changes_nothing():
    _, results, _, editor = _hear("amend_08.wav", then="amend_27.wav")  # then other talk
    assert [r.action for r in results] == ["ask", "none"]
    assert editor.leg.speed == pytest.approx(3.0) and editor.pending is None


def _understood(name: str, keyword: str | None):
    """What the Whisper channel does with the run of clip ``name`` spotted as ``keyword``."""
    speech = sf.read(str(DATA / name), dtype="float32")[0]
    listener = Listener(PlanEditor(RulesParser().parse(BASE_INSTRUCTION)))
    try:
        return listener.understand(speech, 0.1, CLIPS[name]["speech_end_s"], keyword)
    finally:
        listener.close()


def test_a_stop_spotted_in_a_long_sentence_of_talk_is_released():
    result = _understood("chat_00.wav", "stop")  # "I think we should buy some bread at the shop..."
    assert result.action == "release" and result.amendment is not None
    assert not result.amendment.applied


def test_the_same_talk_without_a_spotted_stop_does_nothing():
    assert _understood("chat_00.wav", None).action == "none"


def test_a_stop_next_to_a_landmark_spotted_as_a_stop_is_released_and_applied():
    name = "unseen2/amend_19.flac"  # "stop next to the white truck"
    speech = sf.read(str(DATA / name), dtype="float32")[0]
    listener = Listener(PlanEditor(RulesParser().parse(BASE_INSTRUCTION)))
    try:
        result = listener.understand(speech, 0.1, 2.2, "stop")
    finally:
        listener.close()
    assert result.action == "release", result
    assert result.amendment.applied and result.amendment.plan.legs[-1].until == "white truck"


def test_a_stop_said_alone_stays_a_stop():
    assert _understood("stop_03.wav", "stop").action == "stop"


def test_a_yes_long_after_the_question_confirms_nothing():
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    listener = Listener(editor)
    faster = sf.read(str(DATA / "amend_08.wav"), dtype="float32")[0]
    yes = sf.read(str(DATA / "confirm_00.wav"), dtype="float32")[0]
    try:
        assert listener.understand(faster, 0.5, 1.0).action == "ask"
        late = 1.0 + listener.settings.confirm_s + 0.5
        result = listener.understand(yes, late, late + 0.5)
    finally:
        listener.close()
    assert result.action == "none" and "no change waiting" in result.amendment.reason
    assert editor.leg.speed == pytest.approx(3.0)


def test_a_stop_at_a_landmark_inside_a_longer_change_spotted_as_a_stop_is_released():
    # Whisper hears "New plan, take the sandy road and stop at the start.": the safety word is
    # a stop at a place, not a stop now, so the change is applied and the brake released.
    result = _understood("amend_23.wav", "stop")
    assert "stop at" in result.text.lower() and not result.text.lower().startswith("stop")
    assert result.action == "release" and result.amendment.applied, result
