"""The run folder's top view frames the route, not the margin around it."""

from __future__ import annotations

import numpy as np
from PIL import Image

from adverbnav.loop import plots
from adverbnav.sim import Sim


def test_a_long_route_fills_its_top_view(tmp_path):
    sim = Sim("paper_study2", seed=0)
    rows = [[t, x, 0.0, 0.0, 1.5] for t, x in enumerate(np.linspace(0.0, 150.0, 300))]
    path = tmp_path / "topview.png"
    plots.top_view(path, sim, rows, leg_switches=[(20.0, 0.0)], failures=[])
    image = np.asarray(Image.open(path).convert("RGB"), dtype=int)
    coloured = (image.max(axis=2) - image.min(axis=2) > 25).mean()  # the map and the colour bar
    height, width = image.shape[:2]
    assert width > 1.5 * height  # follows the route's shape
    assert coloured > 0.25, f"only {coloured:.0%} of the figure is map; the rest is margin"


def test_view_limits_pad_the_path_inside_the_world():
    extent = (-10.0, 200.0, -50.0, 50.0)
    xlim, ylim = plots.view_limits(extent, np.array([[0.0, 0.0], [100.0, 5.0]]))
    assert xlim == (-10.0, 115.0)
    assert ylim == (-15.0, 20.0)
    assert plots.view_limits(extent, np.zeros((0, 2))) == ((-10.0, 200.0), (-50.0, 50.0))
