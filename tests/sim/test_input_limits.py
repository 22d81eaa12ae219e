"""Scenario files and sim options a hostile user can write: one sentence and exit 2."""

from __future__ import annotations

import pytest

from adverbnav.errors import ScenarioError
from adverbnav.sim.world import load_scenario, parse_scenario
from tests.cli_runner import assert_one_line_error

BASE = {"name": "t", "bounds": [-20, -30, 90, 40], "start": {"at": [0, 0]}}


def _road(**segment):
    return {
        "id": "a",
        "material": "asphalt road",
        "width_m": 3,
        "start": [0, 0, 0],
        "segments": [segment],
    }


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"bounds": [float("nan"), -30, 90, 40]}, ("bounds[0]", "finite")),
        ({"roads": [_road(straight=float("inf"))]}, ("straight", "finite")),
        ({"roads": [_road(straight=1e9)]}, ("straight", "20000")),
        ({"roads": [_road(arc={"radius_m": 1e4, "angle_deg": 3600})]}, ("roads[0]", "20000 m")),
        ({"name": "../../etc/x"}, ("name",)),
        ({"seed": -1}, ("seed",)),
        ({"start": {"at": [1e5, 0]}}, ("start.at", "outside the bounds")),
        ({"background": {"patches": [{"material": "mud", "share": 0.5, "scale_m": 0.001}]}},
         ("scale_m",)),
        ({"objects": [{"kind": "rock", "at": [0, 0], "scale": 1e300}]}, ("scale",)),
    ],
)  # fmt: skip
def test_unbounded_scenario_values_are_one_sentence(change, words):
    with pytest.raises(ScenarioError) as info:
        parse_scenario({**BASE, **change}, "test")
    message = str(info.value)
    assert "\n" not in message
    for word in words:
        assert word in message


def test_bad_yaml_is_reported_on_one_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("name: t\nbounds: [0, 0, 1, 1]\n  start: {at: [0, 0]}\n")
    with pytest.raises(ScenarioError, match="line 3, column 3") as info:
        load_scenario(path)
    assert "\n" not in str(info.value)


def test_a_binary_scenario_file_is_one_sentence(tmp_path):
    path = tmp_path / "bin.yaml"
    path.write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(ScenarioError, match="not UTF-8"):
        load_scenario(path)


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--top-res", "0"], ("--top-res", "[0.01, 100]")),
        (["--top-res", "0.0001"], ("--top-res",)),
        (["--top-res", "nan"], ("--top-res",)),
        (["--pose", "nan,nan,nan"], ("--pose", "finite")),
        (["--pose", "1e300,0,0"], ("--pose", "outside the world")),
        (["--size", "100000x100000"], ("--size", "4096")),
        (["--seed", "-1"], ("--seed", "4294967295")),
    ],
)
def test_sim_view_options_are_bounded(argv, words, tmp_path):
    assert_one_line_error(
        ["sim", "view", "short_road", "--out", str(tmp_path / "v"), *argv], *words
    )
    assert not (tmp_path / "v").exists()


def test_sim_view_refuses_a_top_view_too_fine_for_a_big_world(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_text("name: big\nbounds: [0, 0, 2000, 2000]\nstart: {at: [1, 1]}\n")
    assert_one_line_error(
        ["sim", "view", str(path), "--top-res", "0.05", "--out", str(tmp_path / "v")],
        "--top-res", "at least",
    )  # fmt: skip


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--seed", "-1"], ("--seed",)),
        (["--size", "100000x100000"], ("--size", "4096")),
        (["--n", "1000000000000"], ("--n", "1000000")),
    ],
)
def test_sim_dataset_options_are_bounded(argv, words, tmp_path):
    out = tmp_path / "ds"
    assert_one_line_error(["sim", "dataset", "--n", "1", "--out", str(out), *argv], *words)
    assert list(tmp_path.iterdir()) == []


def test_sim_outputs_onto_a_file_fail_before_work(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert_one_line_error(["sim", "dataset", "--n", "1", "--out", str(blocker)], "is a file")
    assert_one_line_error(["sim", "view", "short_road", "--out", str(blocker / "v")], "file")
