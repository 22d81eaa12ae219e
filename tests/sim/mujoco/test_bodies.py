"""Every object kind is a solid body whose class the labels show from all four sides."""

from __future__ import annotations

import math

import numpy as np
import pytest

from adverbnav.sim import SimConfig
from adverbnav.sim.classes import CLASS_IDS, OBJECT_KINDS
from adverbnav.sim.world import parse_scenario

pytestmark = pytest.mark.usefixtures("gl")


def test_each_kind_seen_from_every_side() -> None:
    from adverbnav.sim.mujoco import MujocoSim, load_mujoco

    mujoco = load_mujoco()
    kinds = list(OBJECT_KINDS)
    gap = 60.0
    sc = parse_scenario(
        {
            "name": "gallery",
            "bounds": [-20.0, -25.0, gap * len(kinds) + 10, 25.0],
            "objects": [
                {"kind": k, "at": [gap * i, 0.0], "heading_deg": 20} for i, k in enumerate(kinds)
            ],
            "start": {"at": [-15.0, 0.0]},
        }
    )
    sim = MujocoSim(sc, config=SimConfig(lighting_strength=0.0))
    sim.reset()
    q = sim.scene.ids["free_q"]
    for i, kind in enumerate(kinds):
        dist = max(3.0 + OBJECT_KINDS[kind].width_m, 1.8 * OBJECT_KINDS[kind].height_m)
        for side in range(4):
            a = side * math.pi / 2
            x, y = gap * i - dist * math.cos(a), -dist * math.sin(a)
            sim.data.qpos[q : q + 3] = x, y, 0.0
            sim.data.qpos[q + 3 : q + 7] = math.cos(a / 2), 0, 0, math.sin(a / 2)
            mujoco.mj_forward(sim.model, sim.data)
            labels = sim.render_labels()
            seen = int(np.sum(labels == CLASS_IDS[kind]))
            assert seen > 150, f"{kind} from side {side}: {seen} px"
            counts = np.bincount(labels.ravel(), minlength=256)
            top = max((CLASS_IDS[k] for k in kinds), key=lambda c: counts[c])
            assert top == CLASS_IDS[kind], f"{kind} from side {side}: most object pixels are {top}"
    geoms = [sim.model.geom(g).name for g in range(sim.model.ngeom)]
    assert sum(n.startswith(f"o{kinds.index('stop sign')}_") for n in geoms) >= 2
