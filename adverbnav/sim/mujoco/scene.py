"""One MuJoCo model per scenario: sky, sun, textured heightfield ground, objects and the car.

The heightfield and the ground texture are declared with their sizes in the MJCF and filled
in after compiling (``hfield_data``, ``tex_data``), so no file is written. ``Scene`` keeps
what the environment needs to read the model back: the ground, the geom -> class table for
the segmentation render, and the ids of the car's joints, actuators and tyres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from adverbnav.control.vehicle import VehicleParams
from adverbnav.geometry.camera import CameraConfig
from adverbnav.sim.classes import CLASS_IDS
from adverbnav.sim.mujoco import load_mujoco
from adverbnav.sim.mujoco.bodies import object_body
from adverbnav.sim.mujoco.car import WHEELS, CarConfig, actuators_xml, car_xml
from adverbnav.sim.mujoco.terrain import Ground, build_ground
from adverbnav.sim.world import World

__all__ = ["GROUND_LABEL", "RenderSettings", "Scene", "build_scene"]

NEAR_M, FAR_M = 0.02, 600.0
"""Clip distances of the renders (m); MuJoCo stores them relative to the model's extent."""
GROUND_LABEL = 255
"""Value of ground pixels in the geom -> class table (their class comes from the material map)."""


@dataclass(frozen=True)
class RenderSettings:
    """What the MuJoCo renderer draws; the defaults are the fast settings measured in docs/mujoco.md."""

    shadows: bool = False
    """Sun shadows (shadow map of ``shadow_size`` px; costs ~3x the frame time on llvmpipe)."""
    shadow_size: int = 1024
    reflections: bool = False
    multisample: int = 0
    """MSAA samples (0 = off)."""


@dataclass
class Scene:
    """A compiled MuJoCo model of one scenario and the tables to read it back."""

    model: object
    ground: Ground
    geom_class: np.ndarray
    """Class id per geom (``GROUND_LABEL`` for the heightfield)."""
    ids: dict[str, int | list[int]] = field(default_factory=dict)


def build_scene(
    world: World,
    params: VehicleParams,
    car: CarConfig,
    camera: CameraConfig,
    start: tuple[float, float, float],
    render: RenderSettings = RenderSettings(),
    timestep_s: float = 0.002,
) -> Scene:
    """Compile the scenario's world with the car placed at ``start`` = (x, y, yaw)."""
    mujoco = load_mujoco()
    ground = build_ground(world)
    my, mx = ground.materials.shape
    ny, nx = ground.heights.shape
    assets: list[str] = []
    objects = []
    for i, o in enumerate(world.objects):
        a, b, _ = o.size
        c, s = math.cos(o.heading), math.sin(o.heading)
        corners = np.array([[a, b], [-a, b], [-a, -b], [a, -b]]) / 2 @ np.array([[c, s], [-s, c]])
        z = float(np.min(ground.height_at(o.x + corners[:, 0], o.y + corners[:, 1]))) - 0.02
        objects.append(object_body(i, o, z, assets))
    sx, sy = ground.size_x / 2, ground.size_y / 2
    x, y, yaw = start
    z0 = float(ground.height_at(x, y)) + 0.01
    shadow = render.shadow_size if render.shadows else 0
    xml = f"""<mujoco model="{world.scenario.name}">
<compiler angle="radian"/>
<option timestep="{timestep_s}" integrator="implicitfast" cone="elliptic"/>
<visual><global offwidth="{camera.width}" offheight="{camera.height}"/>
<quality shadowsize="{shadow}" offsamples="{render.multisample}"/>
<headlight ambient="0.45 0.45 0.45" diffuse="0.3 0.3 0.3" specular="0 0 0"/>
</visual>
<asset>
<texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.7 0.9" rgb2="0.85 0.88 0.92" width="64" height="64"/>
<texture name="ground" type="2d" builtin="flat" width="{mx}" height="{my}" rgb1="0.5 0.5 0.5"/>
<material name="ground" texture="ground" texrepeat="1 1" reflectance="{0.2 if render.reflections else 0}" specular="0"/>
<hfield name="ground" nrow="{ny}" ncol="{nx}" size="{sx} {sy} {ground.h_range} 0.5"/>
{"".join(assets)}
</asset>
<worldbody>
<light name="sun" directional="true" pos="0 0 50" dir="-0.3 0.2 -1" diffuse="0.75 0.75 0.72" specular="0.1 0.1 0.1" castshadow="{str(render.shadows).lower()}"/>
<geom name="ground" type="hfield" hfield="ground" material="ground" friction="0.01 0.005 0.0001" condim="3"
  pos="{ground.x0 + sx} {ground.y0 + sy} {ground.h_min}"/>
{"".join(objects)}
{car_xml(params, car, camera, (x, y, z0, yaw))}
</worldbody>
{actuators_xml(params, car)}
<sensor><accelerometer name="accel" site="imu"/><gyro name="gyro" site="imu"/>
<framequat name="attitude" objtype="site" objname="imu"/></sensor>
</mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    model.vis.map.znear = NEAR_M / model.stat.extent
    model.vis.map.zfar = FAR_M / model.stat.extent
    hid = model.hfield("ground").id
    data = (ground.heights - ground.h_min) / ground.h_range
    model.hfield_data[model.hfield_adr[hid] : model.hfield_adr[hid] + nx * ny] = data.ravel()
    tid = model.texture("ground").id
    adr = model.tex_adr[tid]
    tex = np.ascontiguousarray(ground.rgb[::-1])
    model.tex_data[adr : adr + tex.size] = tex.ravel()
    return Scene(model, ground, _geom_classes(model, world), _ids(model, mujoco))


def _geom_classes(model, world: World) -> np.ndarray:
    table = np.zeros(model.ngeom, np.uint8)
    vehicle = CLASS_IDS["vehicle"]
    car_body = model.body("car").id
    for g in range(model.ngeom):
        name = model.geom(g).name
        if name == "ground":
            table[g] = GROUND_LABEL
        elif name.startswith("o") and "_" in name and name[1 : name.index("_")].isdigit():
            table[g] = world.objects[int(name[1 : name.index("_")])].class_id
        elif model.body_rootid[model.geom_bodyid[g]] == car_body:
            table[g] = vehicle
    return table


def _ids(model, mujoco) -> dict[str, int | list[int]]:
    jnt = mujoco.mjtObj.mjOBJ_JOINT
    act = mujoco.mjtObj.mjOBJ_ACTUATOR

    def qadr(name: str) -> int:
        return int(model.jnt_qposadr[mujoco.mj_name2id(model, jnt, name)])

    def vadr(name: str) -> int:
        return int(model.jnt_dofadr[mujoco.mj_name2id(model, jnt, name)])

    return {
        "car_body": model.body("car").id,
        "free_q": qadr("car"),
        "free_v": vadr("car"),
        "steer_q": [qadr(f"steer_{n}") for n in ("fl", "fr")],
        "spin_v": [vadr(f"spin_{n}") for n in WHEELS],
        "tyres": [model.geom(f"tyre_{n}").id for n in WHEELS],
        "wheel_bodies": [model.body(f"wheel_{n}").id for n in WHEELS],
        "act_steer": [mujoco.mj_name2id(model, act, f"steer_{n}") for n in ("fl", "fr")],
        "act_torque": [mujoco.mj_name2id(model, act, f"torque_{n}") for n in WHEELS],
        "imu": model.site("imu").id,
        "camera": model.camera("front").id,
    }
