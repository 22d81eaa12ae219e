"""Said turns at a fork of two same-terrain branches, and skipping a leg whose landmark is
never seen, in closed loop (oracle segmenter; the benchmark runs the shipped one)."""

import json
from pathlib import Path

import numpy as np
import pytest

from adverbnav.language.rules import RulesParser
from adverbnav.loop.runner import RunConfig, run_closed_loop

SHORT = str(Path(__file__).parent / "data" / "short_road.yaml")


def _config(scenario: str, seed: int = 1) -> RunConfig:
    return RunConfig(
        scenario=scenario, seed=seed, segmenter="oracle", progress=False, video=False, plots=False
    )


def _last_row(folder: Path) -> np.void:
    rows = np.genfromtxt(folder / "trajectory.csv", delimiter=",", names=True, dtype=None)
    return rows[-1]


@pytest.mark.slow
@pytest.mark.parametrize("side", ["left", "right"])
def test_the_said_turn_decides_the_branch(side, tmp_path):
    plan = RulesParser().parse(f"take the {side} road at the red barn")
    result = run_closed_loop(plan, _config("fork_same_terrain"), tmp_path)
    y = float(_last_row(result.folder)["y"])
    assert (y > 5.0) if side == "left" else (y < -5.0)
    events = json.loads((result.folder / "events.json").read_text())
    assert any(e["kind"] == "fork" and side in e["detail"] for e in events)


@pytest.mark.slow
def test_a_later_landmark_seen_first_skips_ahead_and_the_route_stops_at_its_last(tmp_path):
    # this world has no water tower (the oracle knows the class, so it can be asked for)
    plan = RulesParser().parse("Drive past the water tower and stop at the parked car.")
    assert [leg.until for leg in plan.legs] == ["water tower", "parked car"]
    result = run_closed_loop(plan, _config(SHORT), tmp_path)
    assert result.summary["success"], result.summary
    events = json.loads((result.folder / "events.json").read_text())
    skips = [e for e in events if e["kind"] == "skip_ahead"]
    assert len(skips) == 1 and "'parked car' (leg 2)" in skips[0]["detail"]
    row = _last_row(result.folder)
    assert 12.0 < float(row["x"]) < 20.0  # stopped short of the car at 20 m, not driven on
