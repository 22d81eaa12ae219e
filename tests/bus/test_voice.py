"""The listener inside ``drive``: spoken stop, carry on and a change of plan, over DDS on
127.0.0.1 with ``sim serve`` as the robot (two processes; the clips go in with ``--say``)."""

from __future__ import annotations

import csv
import json
import time
from pathlib import Path

import pytest

from adverbnav.voice.keywords import DEFAULT_KEYWORDS
from tests.bus.test_drive import ROOT, _adverbnav, _folder

VOICE = ROOT / "tests" / "data" / "voice"


@pytest.mark.parametrize(
    "options",
    [
        ["--say=soon:stop.wav"],
        ["--say=-1:stop.wav"],
        ["--say=2:no_such_clip.wav"],
        [f"--say=2:{VOICE / 'stop_00.wav'}", "--listen"],
    ],
)
def test_bad_voice_options_are_one_sentence_before_the_node_starts(
    tmp_path: Path, options: list[str]
) -> None:
    from tests.cli_runner import assert_one_line_error

    line = assert_one_line_error(["drive", "--instruction", "drive on the road", "--out",
                                  str(tmp_path), "--camera-info-timeout=0.1", *options])  # fmt: skip
    assert "--say" in line or "audio file" in line, line
    assert not list(tmp_path.iterdir())  # refused before the node started: no run folder


@pytest.mark.slow
def test_spoken_stop_zeroes_cmd_vel_and_the_robot_stands_until_carry_on(
    tmp_path: Path, ros_domain: int
) -> None:
    from adverbnav.bus.dds import LATCHED, Node

    events: list[dict] = []
    statuses: list[dict] = []
    plans: list[dict] = []
    with Node("observer") as node:
        node.subscribe("/adverbnav/events", "std_msgs/msg/String",
                       lambda m: events.append(json.loads(m.data)))  # fmt: skip
        node.subscribe("/adverbnav/status", "std_msgs/msg/String",
                       lambda m: statuses.append(json.loads(m.data)))  # fmt: skip
        node.subscribe("/adverbnav/plan", "std_msgs/msg/String",
                       lambda m: plans.append(json.loads(m.data)), LATCHED)  # fmt: skip
        serve = _adverbnav("sim", "serve", "--scenario", "short_road", "--max-time", "24",
                           "--out", str(tmp_path), log=tmp_path / "serve.log")  # fmt: skip
        drive = _adverbnav(
            "drive", "--instruction", "Drive on the asphalt road", "--exit-on-silence", "3",
            "--watchdog", "5", "--out", str(tmp_path),
            "--say", f"4:{VOICE / 'stop_00.wav'}", "--say", f"7:{VOICE / 'resume_00.wav'}",
            "--say", f"13:{VOICE / 'amend_04.wav'}", log=tmp_path / "drive.log",
        )  # fmt: skip
        try:
            assert serve.wait(timeout=900) == 1, (tmp_path / "serve.log").read_text()  # time limit
            assert drive.wait(timeout=120) == 0, (tmp_path / "drive.log").read_text()
            time.sleep(0.5)
        finally:
            for proc in (serve, drive):
                if proc.poll() is None:
                    proc.kill()
                    proc.wait()
    folder = _folder(tmp_path, "drive")
    summary = json.loads((folder / "summary.json").read_text())
    voice = summary["voice"]
    stop, *spurious = voice["stops"]
    # a keyword hit that Whisper then hears as something else is released, not kept: "half
    # speed" under the car's noise at 2.9 m/s is sometimes spotted as a stop (docs/voice.md)
    released = [a for a in voice["amendments"] if a["action"] == "release"]
    assert len(spurious) <= len(released), (voice["stops"], voice["amendments"])
    # the spotter names its first guess among the safety words (stop_00 may be logged as "whoa")
    assert stop["word"] in DEFAULT_KEYWORDS and stop["word_end"] is not None
    assert stop["command_t"] >= stop["word_end"] and stop["speed_mps"] > 1.0
    resumed = [a for a in voice["amendments"] if a["action"] == "resume"]
    assert resumed, voice["amendments"]
    resume_t = resumed[0]["t"]
    assert resume_t > stop["command_t"] + 2.0
    assert voice["final_plan"]["legs"][0]["speed"] == pytest.approx(1.5)  # "half speed"

    with open(folder / "commands.csv") as handle:
        rows = [(float(r["t"]), float(r["cmd_speed"]), r["status"]) for r in csv.DictReader(handle)]
    before = [v for t, v, _ in rows if t < stop["command_t"] - 1e-6]
    held = [(v, s) for t, v, s in rows if stop["command_t"] - 1e-6 < t < resume_t - 1e-6]
    assert before and max(before) > 1.0
    assert held and all(v == 0.0 and s == "held" for v, s in held), held  # cmd_vel zero at once

    robot = _folder(tmp_path, "serve-short_road")
    with open(robot / "trajectory.csv") as handle:
        truth = [(float(r["t"]), float(r["v"])) for r in csv.DictReader(handle)]
    standing = [v for t, v in truth if stop["command_t"] + 1.5 < t < resume_t]
    assert standing and all(v == 0.0 for v in standing)  # stood within its braking distance
    assert max(v for t, v in truth if t > resume_t + 1.0) > 0.5  # drove on after "carry on"

    logged = json.loads((folder / "events.json").read_text())
    for record in (logged, events):  # in the run folder and on the events topic
        kinds = {e["kind"] for e in record if e.get("source") == "voice"}
        assert {"speech_start", "speech_end", "keyword", "utterance"} <= kinds, record
        assert any(e["kind"] == "voice_stop" for e in record)
    assert any(e["kind"] == "plan" and e.get("source") == "voice" for e in logged)
    heard = [h for s in statuses for h in s.get("heard", [])]
    assert any(h["kind"] == "keyword" for h in heard), statuses
    assert any(h["kind"] == "utterance" for h in heard), statuses
    assert plans and plans[-1]["legs"][0]["speed"] == pytest.approx(1.5)
