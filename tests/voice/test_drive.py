"""A closed-loop run with a spoken stop fed at a simulated time: the car brakes and stands."""

import json
from pathlib import Path

import pytest

from adverbnav.control.vehicle import Vehicle
from adverbnav.language.rules import RulesParser
from adverbnav.loop.runner import RunConfig, run_closed_loop
from adverbnav.voice.drive import VoiceConfig
from adverbnav.voice.feed import parse_say

DATA = Path(__file__).parents[1] / "data" / "voice"


@pytest.mark.slow
def test_a_spoken_stop_holds_the_car_within_its_braking_distance(tmp_path):
    plan = RulesParser().parse("drive on the asphalt road at 2 m/s")
    voice = VoiceConfig(say=(parse_say(f"5:{DATA / 'stop_00.wav'}"),))
    config = RunConfig(scenario="short_road", segmenter="oracle", max_time_s=14.0, video=False,
                       plots=False, progress=False, voice=voice)  # fmt: skip
    result = run_closed_loop(plan, config, tmp_path)
    stops = result.summary["voice"]["stops"]
    assert len(stops) == 1 and stops[0]["latency_s"] <= 0.3
    ready = stops[0]["heard_t"] + stops[0]["processing_s"]
    assert ready <= stops[0]["command_t"] < ready + 0.0101  # the substep after, not the next tick
    assert result.summary["voice"]["held_at_end"]
    rows = (result.folder / "trajectory.csv").read_text().splitlines()[1:]
    t_v_x = [(float(r.split(",")[0]), float(r.split(",")[4]), float(r.split(",")[1])) for r in rows]
    end = stops[0]["word_end"]
    at_word = min(t_v_x, key=lambda r: abs(r[0] - end))
    last = t_v_x[-1]
    assert abs(last[1]) < 0.05
    reaction = stops[0]["latency_s"] * at_word[1]
    braking = at_word[1] ** 2 / (2 * Vehicle().params.max_brake)
    assert last[2] - at_word[2] <= reaction + braking + 0.3
    events = json.loads((result.folder / "events.json").read_text())
    assert any(e["source"] == "voice" and e["kind"] == "keyword" for e in events)
