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
    # the latency holds the keyword channel's wall-clock processing, so it is bounded by the
    # benchmark, not here (a loaded machine makes it longer); the car must stop within it
    assert len(stops) == 1 and stops[0]["latency_s"] >= 0.0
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


@pytest.mark.slow
def test_a_change_of_plan_said_at_full_speed_is_applied_and_the_car_drives_on(tmp_path):
    """Under the car's noise at 3 m/s "half speed" may be spotted as a stop: the Whisper
    channel then releases the brake, and either way the car drives on at the new cap."""
    plan = RulesParser().parse("drive on the asphalt road at 3 m/s")
    voice = VoiceConfig(say=(parse_say(f"6:{DATA / 'amend_04.wav'}"),))
    config = RunConfig(scenario="short_road", segmenter="oracle", max_time_s=16.0, video=False,
                       plots=False, progress=False, voice=voice)  # fmt: skip
    result = run_closed_loop(plan, config, tmp_path)
    summary = result.summary["voice"]
    heard = [a for a in summary["amendments"] if a["applied"]]
    assert len(heard) == 1 and heard[0]["kind"] == "speed", summary["amendments"]
    assert heard[0]["action"] == ("release" if summary["stops"] else "amend")
    assert not summary["held_at_end"]
    assert summary["final_plan"]["legs"][0]["speed"] == pytest.approx(1.5)
    rows = (result.folder / "trajectory.csv").read_text().splitlines()[1:]
    later = [float(r.split(",")[4]) for r in rows if float(r.split(",")[0]) > heard[0]["t"] + 3.0]
    assert later and max(later) < 1.5 + 0.2 and later[-1] > 1.0
