"""Parse-guided re-decoding: a first reading the editor cannot use is decoded again."""

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from adverbnav.language.rules import RulesParser
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.feed import CHUNK_S, AudioSchedule, SaidClip
from adverbnav.voice.grading import BASE_INSTRUCTION, grade
from adverbnav.voice.listener import Listener, ListenerSettings
from adverbnav.voice.redecode import (
    RedecodeSettings,
    acceptable,
    choose,
    denoise,
    louder,
    worth_redecoding,
)

DATA = Path(__file__).parents[1] / "data" / "voice"


def _editor() -> PlanEditor:
    return PlanEditor(RulesParser().parse(BASE_INSTRUCTION))


def _hear(
    path: str,
    redecode: bool = True,
    speed: float | None = None,
    start_within_s: float = math.inf,
):
    """Say the clip ``path`` (set/file) at 0.5 s as the amend benchmark does (under the car's
    noise at the manifest's speed, or ``speed``); the results, the editor and the plan before."""
    folder, name = path.split("/")
    clips = json.loads((DATA / folder / "manifest.json").read_text())["clips"]
    clip = next(c for c in clips if c["file"] == name)
    editor = _editor()
    before = editor.plan
    again = RedecodeSettings(start_within_s=start_within_s) if redecode else None
    listener = Listener(editor, dataclasses.replace(ListenerSettings(), redecode=again))
    speech = sf.read(str(DATA / path), dtype="float32")[0]
    speed = clip.get("car_speed_mps", speed)
    placed = [SaidClip(0.5, Path(name), speech, clip.get("speech_end_s"))]
    schedule = AudioSchedule(placed, seed=0, noise_rms=0.01 if speed else 0.005)
    end = 0.5 + clip["speech_end_s"] + 1.0
    steps = int(round(end / CHUNK_S))
    for i in range(steps):
        t0, t1 = i * CHUNK_S, (i + 1) * CHUNK_S
        listener.feed(schedule.chunk(t0, t1, speed or 2.0), t1)
    listener.flush(steps * CHUNK_S)
    results = listener.due(end + 120.0)
    listener.close()
    return results, editor, before, clip.get("expect")


# -- which readings are decoded again, which alternatives are taken (real editor, text) ------
def test_a_reading_rejected_for_what_it_heard_is_decoded_again():
    assert worth_redecoding(_editor().amend("Could you drop the steep little?"))
    assert worth_redecoding(_editor().amend("Keep off the glass."))  # no terrain it knows


def test_a_reading_rejected_for_what_it_meant_is_not():
    assert not worth_redecoding(_editor().amend("don't go any faster"))
    assert not worth_redecoding(_editor().amend("faster, no, slower"))
    assert not worth_redecoding(_editor().amend("slower"))  # applied
    assert not worth_redecoding(_editor().amend("a bit faster"))  # asked back


def test_an_alternative_is_never_a_resume_a_stop_or_a_yes():
    for text in ("carry on", "stop", "yes"):
        assert not acceptable(_editor().amend(text)), text
    assert acceptable(_editor().amend("slower"))
    assert acceptable(_editor().amend("a bit faster"))  # asked back: still a question


def test_a_first_reading_rejected_drops_the_question_so_no_alternative_confirms_it():
    editor = _editor()
    assert editor.amend("a bit faster").proposal is not None
    assert worth_redecoding(editor.amend("yeah the steep"))
    assert editor.pending is None and not editor.amend("yes").applied


def test_a_change_is_taken_only_when_two_hypotheses_agree_on_it():
    heard = ["That void, that mode.", "Avoid the mud.", "And avoid the mud."]
    assert choose(heard, _editor()) == "Avoid the mud."
    chatter = ["The dirt climbed onto the rock edge.", "The dirt climbed onto the rocky edge."]
    assert choose(chatter, _editor()) is None  # two different changes, one hypothesis each
    assert choose(chatter[:1], _editor(), agree=1) == chatter[0]


def test_choosing_leaves_the_editor_as_it_was():
    editor = _editor()
    editor.amend("slower")
    plan, history = editor.plan, list(editor.history)
    assert choose(["Cancel that.", "cancel that"], editor) == "Cancel that."
    assert editor.plan == plan and editor.history == history


# -- the audio readings ----------------------------------------------------------------------
def test_denoise_takes_stationary_noise_off_and_keeps_a_tone():
    rng = np.random.default_rng(0)
    t = np.arange(32_000) / 16_000
    tone = (0.1 * np.sin(2 * np.pi * 440 * t) * (t > 0.5) * (t < 1.5)).astype(np.float32)
    noise = (0.02 * rng.standard_normal(t.size)).astype(np.float32)
    out = denoise(tone + noise)
    quiet = (t < 0.4) | (t > 1.6)
    assert np.std(out[quiet]) < 0.6 * np.std(noise[quiet])  # about -6 dB
    loud = (t > 0.6) & (t < 1.4)
    assert np.corrcoef(out[loud], tone[loud])[0, 1] > 0.95


def test_louder_scales_to_the_peak_and_short_audio_is_left_alone():
    x = np.full(1000, 0.02, np.float32)
    assert np.percentile(np.abs(louder(x)), 99.9) == pytest.approx(0.5, rel=1e-3)
    short = np.ones(100, np.float32)
    assert np.array_equal(denoise(short), short)


# -- the whole listener on real audio through the real transcriber ---------------------------
@pytest.mark.slow
def test_a_misheard_avoid_under_the_car_noise_is_decoded_again_and_applied():
    # "avoid the mud" at 3 m/s: first heard "That void, ..." on most CPUs, but Whisper's int8
    # kernels differ between them, and some hear "That voids no mud." at once
    path = "unseen2/amend_17.flac"
    plain, _, before, expect = _hear(path, redecode=False)
    right_at_once = bool(plain[0].amendment and grade(plain[0].amendment, expect, before))
    results, editor, before, expect = _hear(path)
    assert results[0].action == "amend", results
    assert grade(results[0].amendment, expect, before) and "mud" in editor.leg.avoid
    if not right_at_once:
        assert results[0].first_reading not in (None, results[0].text)


@pytest.mark.slow
def test_a_first_reading_done_too_late_is_not_decoded_again():
    # no first reading is done within 0 s, so the 2.5 s bound wins over a second reading
    results, _, _, _ = _hear("unseen2/amend_17.flac", start_within_s=0.0)
    plain, _, _, _ = _hear("unseen2/amend_17.flac", redecode=False)
    assert results[0].first_reading is None
    assert results[0].text == plain[0].text


@pytest.mark.slow
def test_a_misheard_change_of_terrain_is_decoded_again_and_applied():
    path = "unseen4/amend_14.flac"  # "back onto the gravel road please", first "Mark, undo ..."
    results, _, before, expect = _hear(path, redecode=False)
    assert not (results[0].amendment and grade(results[0].amendment, expect, before))
    results, editor, before, expect = _hear(path)
    assert grade(results[0].amendment, expect, before), results
    assert editor.leg.terrain[0] == "gravel road"


@pytest.mark.slow
def test_chatter_decoded_again_is_still_not_applied():
    # "The goat climbed onto the rocky ledge." at 3 m/s, first heard "The dirt climbed onto
    # the rockhead edge." (no terrain it knows); one hypothesis says "the rock edge", another
    # "the rocky edge": no two agree, so nothing is applied
    results, editor, _, _ = _hear("unseen3/chat_07.flac", speed=3.0)
    assert [r.action for r in results] == ["none"], results
    assert editor.history == [] and editor.pending is None and results[0].first_reading is None
