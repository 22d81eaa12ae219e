"""Scenario elevation: flat by default, each feature where and as high as it says."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adverbnav.errors import ScenarioError
from adverbnav.sim.elevation import height_grid
from adverbnav.sim.world import World, load_scenario, parse_scenario


def _world(elevation: dict) -> World:
    return World(
        parse_scenario(
            {
                "name": "hilly",
                "bounds": [-20.0, -20.0, 60.0, 20.0],
                "roads": [
                    {
                        "id": "r",
                        "material": "asphalt road",
                        "width_m": 4.0,
                        "start": [0.0, 0.0, 0.0],
                        "segments": [{"straight": 40.0}],
                    }
                ],
                "start": {"at": [0.0, 0.0]},
                "elevation": elevation,
            }
        )
    )


def test_shipped_scenarios_load_flat() -> None:
    for name in ("short_road", "paper_study1", "paper_study2"):
        assert load_scenario(name).elevation.flat


def test_hill_peak_and_tilt_grade() -> None:
    w = _world({"hills": [{"center": [10, 5], "radius_m": 3, "height_m": 2}]})
    h = w.scenario.elevation.height(w, np.array([10.0, 10.0]), np.array([5.0, 5.0 + 3.0]))
    assert h == pytest.approx([2.0, 2.0 * math.exp(-0.5)])
    w = _world({"tilts": [{"heading_deg": 90, "grade_deg": 5}]})
    h = w.scenario.elevation.height(w, np.array([3.0, 3.0]), np.array([0.0, 10.0]))
    assert h[1] - h[0] == pytest.approx(10 * math.tan(math.radians(5)))


def test_road_grade_bank_and_hillside_cut() -> None:
    prof = {
        "road": "r",
        "grade_deg": 3,
        "bank_deg": 2,
        "hillside": {"side": "left", "slope_deg": 20, "width_m": 10},
    }
    w = _world({"roads": [prof]})
    e = w.scenario.elevation
    rise = math.tan(math.radians(3))
    centre = e.height(w, np.array([0.0, 20.0]), np.array([0.0, 0.0]))
    assert centre == pytest.approx([0.0, 20 * rise], abs=1e-6)
    edge_l, edge_r = e.height(w, np.array([20.0, 20.0]), np.array([1.9, -1.9]))
    assert edge_l - edge_r == pytest.approx(3.8 * math.tan(math.radians(2)), abs=1e-3)
    up, down = e.height(w, np.array([20.0, 20.0]), np.array([7.0, -7.0]))
    bed = 20 * rise
    assert up - bed == pytest.approx(
        2 * math.tan(math.radians(2)) + 5 * math.tan(math.radians(20)), abs=0.02
    )
    assert down < bed - 1.5


def test_bump_and_ramp_on_the_road_only() -> None:
    w = _world(
        {
            "bumps": [{"along": {"road": "r", "s_m": 10}, "height_m": 0.1, "length_m": 1.0}],
            "ramps": [
                {"along": {"road": "r", "s_m": 30}, "height_m": 0.3, "length_m": 2.0, "flat_m": 3.0}
            ],
        }
    )
    e = w.scenario.elevation
    xs = np.array([10.0, 10.6, 30.0, 31.4, 33.0, 10.0])
    ys = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 5.0])
    assert e.height(w, xs, ys) == pytest.approx([0.1, 0.0, 0.3, 0.3, 0.0, 0.0], abs=1e-6)
    grid = height_grid(w, np.arange(0, 40, 0.5), np.array([0.0]))
    assert grid.shape == (1, 80) and grid.max() == pytest.approx(0.3)


def test_elevation_naming_an_unknown_road_is_a_scenario_error() -> None:
    with pytest.raises(ScenarioError, match="nowhere"):
        _world({"roads": [{"road": "nowhere", "grade_deg": 2}]})
    with pytest.raises(ScenarioError, match="grade_deg"):
        _world({"roads": [{"road": "r", "grade_deg": 45}]})
