"""The answer to a question heard by its sound: a misheard short yes confirms, a no never does."""

import json
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from adverbnav.language.rules import RulesParser
from adverbnav.language.speech import shared_transcriber
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.answer import AnswerSettings, may_be_answer, sounds_like_yes
from adverbnav.voice.grading import BASE_INSTRUCTION
from adverbnav.voice.listener import Listener, ListenerSettings

DATA = Path(__file__).parents[1] / "data" / "voice"


def _clip(path: str) -> tuple[np.ndarray, dict]:
    """A clip's samples and its manifest entry (``set/file``, or ``file`` of the main set)."""
    folder, _, name = path.rpartition("/")
    clips = json.loads((DATA / folder / "manifest.json").read_text())["clips"]
    return sf.read(str(DATA / path), dtype="float32")[0], next(
        c for c in clips if c["file"] == name
    )


def _transcriber():
    return shared_transcriber(ListenerSettings().asr)


def _asked(settings: ListenerSettings | None = None) -> Listener:
    """A listener whose editor has just asked back a faster speed."""
    listener = Listener(PlanEditor(RulesParser().parse(BASE_INSTRUCTION)), settings)
    assert listener.editor.amend("a bit faster").proposal is not None
    return listener


def test_only_a_short_reading_without_a_refusal_may_be_an_answer():
    settings = AnswerSettings()
    assert may_be_answer("be apt", settings) and may_be_answer("i that's it", settings)
    assert not may_be_answer("yes not right", settings)
    assert not may_be_answer("nah leave it", settings)
    assert not may_be_answer("stop", settings)
    assert not may_be_answer("the weather is lovely today isn't it", settings)
    assert not may_be_answer("", settings)


def test_the_log_probabilities_favour_what_was_said():
    speech, _ = _clip("unseen14/confirm_00.flac")  # "Yes."
    yes, no, long = _transcriber().log_probs(speech, ["Yes.", "No.", "Take the gravel road."])
    assert yes > no + 5 and yes > long
    assert _transcriber().log_probs(speech, []) == []


@pytest.mark.slow
def test_a_misheard_yep_sounds_like_a_yes():
    speech, _ = _clip(
        "unseen14/confirm_02.flac"
    )  # "Yep.", heard "Be apt." under the benchmark's noise
    assert sounds_like_yes(_transcriber(), speech, "be apt")


@pytest.mark.slow
def test_refusals_do_not_sound_like_a_yes():
    for path, heard in (
        ("refusals/refuse_04_0.flac", "i got to you"),  # "Negative."
        ("refusals/refuse_10_1.flac", "and slowly out"),  # "Absolutely not."
        ("refusals/refuse_17_0.flac", "stay on"),  # "Nah."
    ):
        speech, _ = _clip(path)
        assert not sounds_like_yes(_transcriber(), speech, heard), path


@pytest.mark.slow
def test_a_yes_heard_as_something_else_confirms_the_change_asked():
    speech, clip = _clip("unseen14/confirm_05.flac")  # "Aye, that's it.", often "I, that's it."
    listener = _asked()
    try:
        heard = listener.understand(speech, 0.1, clip["speech_end_s"])
    finally:
        listener.close()
    assert heard.amendment.confirmed and listener.editor.leg.speed > 3.0, heard
    if heard.first_reading is not None:
        assert heard.text == "yes"


@pytest.mark.slow
def test_a_change_said_while_a_question_waits_is_that_change_not_a_yes():
    speech, clip = _clip("amend_16.wav")  # "stay off the sand"
    listener = _asked()
    try:
        heard = listener.understand(speech, 0.1, clip["speech_end_s"])
    finally:
        listener.close()
    assert heard.action == "amend" and not heard.amendment.confirmed
    assert listener.editor.leg.avoid == ["sand"] and listener.editor.leg.speed == pytest.approx(3.0)
