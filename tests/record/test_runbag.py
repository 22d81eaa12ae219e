"""Every run writes run.mcap; replayed, it gives back the commands the run issued."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from adverbnav.language.rules import RulesParser
from adverbnav.loop.runner import RunConfig, run_closed_loop
from adverbnav.record.bag import read_bag

SHORT_ROAD = "Drive on the asphalt road. After the parked car take the sandy road."


@pytest.mark.slow
def test_run_bag_replays_to_the_same_commands(tmp_path: Path) -> None:
    from adverbnav.bus.replay import ReplaySettings, replay
    from adverbnav.perception.segmenter import create

    plan = RulesParser().parse(SHORT_ROAD)
    config = RunConfig(scenario="short_road", seed=2, max_time_s=4.0, video=False, plots=False,
                       progress=False, bag="png")  # fmt: skip
    result = run_closed_loop(plan, config, tmp_path)
    bag = result.folder / "run.mcap"
    topics = {m.topic for m in read_bag(bag)}
    assert {"/camera/image_raw/compressed", "/cmd_vel", "/fix", "/imu", "/odom",
            "/adverbnav/estimate", "/sim/truth", "/adverbnav/grid"} <= topics  # fmt: skip
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".run.")]  # moved, not copied
    segmenter = create("lseg-mini")
    try:
        summary, folder = replay(
            bag, plan, segmenter, tmp_path / "replay", ReplaySettings(video=False)
        )
    finally:
        segmenter.close()
    assert summary["compared"] == summary["frames"] == 40
    assert summary["max_speed_diff"] < 1e-6 and summary["max_yaw_rate_diff"] < 1e-6, summary
    assert json.loads((folder / "summary.json").read_text())["compared"] == 40


def test_no_bag_when_asked(tmp_path: Path) -> None:
    plan = RulesParser().parse(SHORT_ROAD)
    config = RunConfig(scenario="short_road", segmenter="oracle", max_time_s=0.3, video=False,
                       plots=False, progress=False, bag="none")  # fmt: skip
    result = run_closed_loop(plan, config, tmp_path)
    assert not (result.folder / "run.mcap").exists()
    config = RunConfig(scenario="short_road", segmenter="oracle", max_time_s=0.3, video=False,
                       plots=False, progress=False)  # fmt: skip
    result = run_closed_loop(plan, config, tmp_path)
    assert (result.folder / "run.mcap").stat().st_size > 0
