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


def _hear(name: str, seed: int = 0):
    editor = PlanEditor(RulesParser().parse(BASE_INSTRUCTION))
    listener = Listener(editor)
    speech = sf.read(str(DATA / name), dtype="float32")[0]
    schedule = AudioSchedule([SaidClip(0.5, Path(name), speech)], seed=seed, noise_rms=0.005)
    end = 0.5 + CLIPS[name]["speech_end_s"]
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
