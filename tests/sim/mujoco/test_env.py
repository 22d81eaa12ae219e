"""MujocoSim: determinism, the car's physics, sensors, events and labels."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from adverbnav.sim import Sim, SimConfig
from adverbnav.sim.classes import CLASS_IDS, ROAD_MATERIALS
from adverbnav.sim.world import parse_scenario

pytestmark = pytest.mark.usefixtures("gl")

QUIET = SimConfig(render_images=False, lighting_strength=0.0, start_offset_m=0.0, start_yaw_deg=0.0)


def _scenario(material: str = "asphalt road", objects=(), elevation=None, length: float = 40.0):
    data = {
        "name": "mj_straight",
        "bounds": [-10.0, -15.0, length + 10.0, 15.0],
        "roads": [
            {
                "id": "r",
                "material": material,
                "width_m": 6.0,
                "start": [-5.0, 0.0, 0.0],
                "segments": [{"straight": length + 10}],
            }
        ],
        "objects": list(objects),
        "start": {"at": [0.0, 0.0]},
        "time_limit_s": 60,
    }
    if material not in ROAD_MATERIALS:
        data["roads"], data["background"] = [], {"material": material}
    if elevation:
        data["elevation"] = elevation
    return parse_scenario(data)


def _sim(scenario, config: SimConfig = QUIET, seed: int = 0):
    from adverbnav.sim.mujoco import MujocoSim

    return MujocoSim(scenario, seed=seed, config=config)


def _drive(sim, actions):
    sim.reset()
    states, obs = [], []
    for a in actions:
        o, ev = sim.step(a, 0.1)
        states.append(sim.truth.state.copy())
        obs.append(o)
        if sim.done:
            break
    return np.array(states), obs


def test_same_seed_same_run() -> None:
    sc = _scenario()
    cfg = SimConfig()
    acts = [[1.5, 0.4]] * 8
    s1, o1 = _drive(_sim(sc, cfg, seed=3), acts)
    s2, o2 = _drive(_sim(sc, cfg, seed=3), acts)
    np.testing.assert_array_equal(s1, s2)
    np.testing.assert_array_equal(o1[-1].image, o2[-1].image)
    assert o1[-1].measurements == o2[-1].measurements and o1[-1].imu == o2[-1].imu


def test_accelerate_brake_and_steer_left() -> None:
    sim = _sim(_scenario())
    s, _ = _drive(sim, [[2.0, 0.0]] * 15)
    assert 2.3 < s[-1, 3] < 3.2
    assert abs(s[-1, 1]) < 0.1 and abs(s[-1, 2]) < 0.03
    for _ in range(15):
        sim.step([-4.0, 0.0], 0.1)
    assert -0.02 < sim.truth.state[3] < 0.1
    s, _ = _drive(sim, [[1.5, 0.0]] * 10 + [[0.0, 1.0]] * 10)
    assert s[-1, 4] > 0.3 and s[-1, 2] > 0.3 and s[-1, 1] > 0.05


def test_mud_gives_the_drive_wheels_less_grip() -> None:
    accel = {}
    for material in ("asphalt road", "mud"):
        s, obs = _drive(_sim(_scenario(material)), [[2.5, 0.0]] * 12)
        accel[material] = (s[-1, 3] - s[4, 3]) / 0.7
        wheel = [m.speed for m in obs[-1].measurements if m.speed is not None][-1]
        if material == "mud":
            assert wheel > s[-1, 3] + 0.3, "the wheels spin faster than the car moves on mud"
    assert accel["asphalt road"] > 2.0
    assert accel["mud"] < 0.75 * accel["asphalt road"]


@pytest.mark.parametrize(("heading", "roll", "pitch"), [(0.0, 0.0, -1.0), (90.0, 1.0, 0.0)])
def test_imu_attitude_on_a_slope(heading: float, roll: float, pitch: float) -> None:
    grade = 6.0
    sc = _scenario(elevation={"tilts": [{"heading_deg": heading, "grade_deg": grade}]})
    sim = _sim(sc)
    sim.reset()
    obs, _ = sim.step([-1.0, 0.0], 0.5)
    imu = obs.imu[-1]
    g = math.radians(grade)
    assert imu.roll == pytest.approx(roll * g, abs=0.02)
    assert imu.pitch == pytest.approx(pitch * g, abs=0.02)
    assert sim.truth.z == pytest.approx(sim.scene.ground.height_at(0.0, 0.0), abs=0.03)
    assert np.linalg.norm(imu.accel) == pytest.approx(9.81, abs=0.3)


def test_ground_labels_agree_with_the_raster_world() -> None:
    sc = parse_scenario(
        {
            "name": "fork",
            "bounds": [-10.0, -20.0, 40.0, 20.0],
            "background": {"material": "grass", "patches": [{"material": "mud", "share": 0.3}]},
            "roads": [
                {
                    "id": "a",
                    "material": "asphalt road",
                    "width_m": 3.0,
                    "points": [[-5, 0], [30, 4]],
                },
                {
                    "id": "s",
                    "material": "sandy road",
                    "width_m": 3.0,
                    "points": [[6, -10], [12, 15]],
                },
            ],
            "start": {"at": [0.0, 0.0], "heading_deg": 5},
        }
    )
    cfg = SimConfig(lighting_strength=0.0, start_offset_m=0.0, start_yaw_deg=0.0)
    mj = _sim(sc, cfg)
    mj.reset()
    raster = Sim(sc, seed=0, config=cfg)
    raster.reset()
    raster.plant.x[:] = mj.truth.state
    raster.plant.x[3:] = 0.0
    raster._observe([])
    a, b = mj.truth.labels, raster.truth.labels
    terrain = [CLASS_IDS[n] for n in (*ROAD_MATERIALS, "grass", "mud")]
    both = np.isin(a, terrain) & np.isin(b, terrain)
    assert both.mean() > 0.4
    assert (a[both] == b[both]).mean() > 0.9
    assert {CLASS_IDS["asphalt road"], CLASS_IDS["sandy road"], CLASS_IDS["grass"]} <= set(
        np.unique(a)
    )


def test_collision_and_misuse() -> None:
    sim = _sim(_scenario(objects=[{"kind": "rock", "at": [6.0, 0.0]}]))
    with pytest.raises(RuntimeError, match="reset"):
        sim.step([0.0, 0.0])
    sim.reset()
    with pytest.raises(ValueError, match="two finite numbers"):
        sim.step([math.nan, 0.0])
    events = []
    for _ in range(60):
        _, ev = sim.step([1.5, 0.0], 0.1)
        events += ev
        if sim.done:
            break
    assert [e.kind for e in events if e.terminal] == ["collision"]
    assert "rock" in events[-1].cause
    with pytest.raises(RuntimeError, match="over"):
        sim.step([0.0, 0.0])


def _cliff_scenario():
    """A road whose rounded end meets a drop (x >= 12 m), beside grass."""
    return parse_scenario(
        {
            "name": "mj_cliff",
            "bounds": [-10.0, -15.0, 30.0, 15.0],
            "background": {"material": "grass"},
            "areas": [{"material": "drop", "polygon": [[12, -15], [30, -15], [30, 15], [12, 15]]}],
            "roads": [
                {
                    "id": "r",
                    "material": "asphalt road",
                    "width_m": 4.0,
                    "start": [-5.0, 0.0, 0.0],
                    "segments": [{"straight": 15.0}],
                }
            ],  # fmt: skip
            "start": {"at": [0.0, 0.0]},
            "time_limit_s": 60,
            "elevation": {"drop_depth_m": DEPTH},
        }
    )


DEPTH = 3.0
"""How deep the test worlds carve their drop (m)."""


def test_the_drop_is_a_cliff_and_driving_into_it_ends_the_run() -> None:
    from adverbnav.sim.elevation import height_grid

    sim = _sim(_cliff_scenario())
    ground = sim.scene.ground
    # a cliff: full depth a metre past the edge, the ground before it untouched
    assert float(ground.height_at(13.0, 0.0)) == pytest.approx(-DEPTH, abs=1e-6)
    assert float(ground.height_at(11.9, 0.0)) == 0.0 and float(ground.height_at(12.0, 5.0)) == 0.0
    s, _ = _drive(sim, [[1.5, 0.0]] * 100)
    ev = [e for e in sim.events if e.terminal]
    assert ev and ev[-1].kind == "off_traversable" and "drop" in ev[-1].cause, ev
    assert 11.8 < ev[-1].position[0] < 12.3  # the centre at the edge, before the cliff
    # a car set down in the drop rests at its bottom (the physics has the cliff too)
    sim.view(16.0, 0.0, 0.0, 0.5)
    assert sim.data.qpos[sim.scene.ids["free_q"] + 2] < -DEPTH + 0.3
    # no heightfield cell that holds other ground moves, on the mountain road between drops
    from adverbnav.sim.mujoco.terrain import build_ground
    from adverbnav.sim.world import World, load_scenario

    plain = load_scenario("paper_study2")
    assert build_ground(World(plain)).heights.shape == (2, 2)  # unset: the drop is painted
    sc = plain.model_copy(
        update={"elevation": plain.elevation.model_copy(update={"drop_depth_m": DEPTH})}
    )
    world = World(sc)
    carved = build_ground(world)
    ny, nx = carved.heights.shape
    xs = np.linspace(carved.x0, carved.x0 + carved.size_x, nx)
    ys = np.linspace(carved.y0, carved.y0 + carved.size_y, ny)
    flat = replace(carved, heights=height_grid(world, xs, ys).astype(np.float64))
    drop = carved.materials == CLASS_IDS["drop"]
    rows, cols = np.nonzero(~drop)
    pick = np.random.default_rng(0).choice(len(rows), 50_000, replace=False)
    px = carved.x0 + (cols[pick] + 0.5) * carved.res
    py = carved.y0 + (rows[pick] + 0.5) * carved.res
    np.testing.assert_allclose(carved.height_at(px, py), flat.height_at(px, py), atol=1e-9)
    assert (carved.heights < flat.heights - 1.0).sum() > 1000  # and the drops are carved
