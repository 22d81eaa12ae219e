"""``MujocoSim``: the scenario world in MuJoCo, with the raster ``Sim``'s API, events and checks.

    sim = MujocoSim("paper_study2", seed=0)
    obs = sim.reset()
    while not sim.done:
        obs, events = sim.step([accel, steer_rate], dt=0.1)

Description: a wheeled 1/10 RC car (``car.py``: sprung wheels, steering servos, rear drive
torque, brakes on all wheels, contacts whose friction is the material under each wheel) on
the scenario's heightfield among solid objects, seen by its front camera.

Action: as ``Sim`` ([accel m/s^2, steer_rate rad/s], clipped to ``VehicleParams``); the driver
turns it into servo targets and wheel torques after the same command delay.

Observation (``MujocoObservation``): ``image`` (RGB uint8), ``measurements`` (``Measurement``:
GNSS position, heading, wheel-odometry speed and the IMU's roll and pitch, each at its
rate and noise),
``imu`` (``ImuSample``: roll, pitch, yaw rate, body accelerations at ``imu_rate_hz``), ``t``.

Truth: as ``Sim`` (state [x, y, yaw, v, steer] at the rear axle, material, mu, traction, skid,
lateral acceleration, slide) plus roll, pitch and the ground height; ``truth.labels`` is
rendered when first read (segmentation + depth), so runs that never read it do not pay.

Termination: the raster ``Sim``'s checks on the true pose (collision with an object's
footprint, water or the drop, skid_off, stuck, timeout, goal); ``skid`` here is a rear-axle
side slip over ``skid_slip_m_s``. The same seed gives the same run.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np

from adverbnav.control.vehicle import Vehicle
from adverbnav.geometry.camera import Camera
from adverbnav.messages import Measurement
from adverbnav.sim.env import Sim, SimConfig, Tracker
from adverbnav.sim.mujoco import RendererUnavailable, load_mujoco
from adverbnav.sim.mujoco.car import Driver, fovy
from adverbnav.sim.mujoco.labels import label_image
from adverbnav.sim.mujoco.scene import build_scene
from adverbnav.sim.mujoco.types import (
    ImuSample,
    MujocoConfig,
    MujocoObservation,
    MujocoTruth,
    PlantPose,
)
from adverbnav.sim.render import Lighting
from adverbnav.sim.world import Scenario, World, load_scenario

__all__ = ["ImuSample", "MujocoConfig", "MujocoObservation", "MujocoSim", "MujocoTruth"]


class MujocoSim(Sim):
    """A closed-loop run in one scenario, in MuJoCo (see the module docstring)."""

    def __init__(
        self,
        scenario: str | Path | Scenario,
        seed: int = 0,
        config: SimConfig | None = None,
        mujoco: MujocoConfig | None = None,
    ) -> None:
        self.mj = load_mujoco()
        self.scenario = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
        self.seed = int(seed)
        self.config = config or SimConfig()
        self.settings = mujoco or MujocoConfig()
        self.world = World(self.scenario)
        self.camera = Camera(self.config.camera)
        self.vehicle = Vehicle(self.config.vehicle)
        self._obj_xy = np.array([[o.x, o.y] for o in self.world.objects]).reshape(-1, 2)
        self._obj_r = np.array([o.radius for o in self.world.objects])
        s = self.settings
        self.scene = build_scene(
            self.world,
            self.config.vehicle,
            s.car,
            self.config.camera,
            self.world.start_pose,
            s.render,
            s.timestep_s,
        )
        self.model = self.scene.model
        self.data = self.mj.MjData(self.model)
        self._renderer = None
        self.fovy_deg = fovy(self.config.camera)
        self.plant: PlantPose | None = None
        self.truth: MujocoTruth | None = None
        self.events = []
        self.done = False
        self.lighting = Lighting()
        ps = self.config.plant
        self._per_substep = max(1, int(round(ps.substep_s / s.timestep_s)))

        def period(rate: float) -> int:
            return max(1, int(round(1.0 / (rate * ps.substep_s)))) if rate > 0 else 0

        self._periods = tuple(
            period(r)
            for r in (ps.gnss_rate_hz, ps.heading_rate_hz, ps.speed_rate_hz, s.imu_rate_hz)
        )

    def close(self) -> None:
        """Free the renderer's GL context."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def view(
        self, x: float, y: float, yaw: float, settle_s: float = 0.3
    ) -> tuple[np.ndarray, np.ndarray]:
        """Stand the car at rest at (x, y, yaw), let it settle ``settle_s`` seconds on the
        ground, and return (RGB frame, labels) without lighting effects (for ``sim view``)."""
        mj, m, d, ids = self.mj, self.model, self.data, self.scene.ids
        mj.mj_resetData(m, d)
        q = ids["free_q"]
        d.qpos[q : q + 3] = x, y, float(self.scene.ground.height_at(x, y)) + 0.03
        d.qpos[q + 3 : q + 7] = self.scene.ground.resting_quat(x, y, yaw)
        m.dof_damping[ids["spin_v"]] = self.settings.car.brake_gain
        for _ in range(int(round(settle_s / m.opt.timestep))):
            mj.mj_step(m, d)
        return self._render("rgb"), self.render_labels()

    # -- the API
    def reset(self) -> MujocoObservation:
        """Start again from the scenario's start (with the seed's small offsets)."""
        mj, m, d, ids = self.mj, self.model, self.data, self.scene.ids
        ss = np.random.SeedSequence([self.seed, 2718])
        self._r_sensor, r_light, r_start, self._r_frame = (
            np.random.default_rng(s) for s in ss.spawn(4)
        )
        cfg = self.config
        mj.mj_resetData(m, d)
        x, y, yaw = self.world.start_pose
        x += r_start.normal(0.0, cfg.start_offset_m)
        y += r_start.normal(0.0, cfg.start_offset_m)
        yaw += math.radians(r_start.normal(0.0, cfg.start_yaw_deg))
        q, v = ids["free_q"], ids["free_v"]
        d.qpos[q : q + 3] = x, y, float(self.scene.ground.height_at(x, y)) + 0.005
        d.qpos[q + 3 : q + 7] = self.scene.ground.resting_quat(x, y, yaw)
        speed = self.scenario.start.speed
        d.qvel[v : v + 3] = speed * math.cos(yaw), speed * math.sin(yaw), 0.0
        r = self.settings.car.wheel_radius_m
        for dof in ids["spin_v"]:
            d.qvel[dof] = speed / r
        mj.mj_forward(m, d)
        self.driver = Driver(cfg.vehicle, self.settings.car, cfg.plant.substep_s)
        self.plant = PlantPose()
        self.plant.substep_s = cfg.plant.substep_s
        self.plant.x = self._state()
        self.lighting = (
            Lighting.sample(r_light, cfg.lighting_strength, noise_std=cfg.image_noise_std)
            if cfg.lighting_strength > 0
            else Lighting(noise_std=cfg.image_noise_std)
        )
        self.events = []
        self.done = False
        cx, cy = self._centre()
        self._track = Tracker(history=[(0.0, cx, cy)])
        self._ground = self.world.physics_at(cx, cy)
        self.truth = self._truth(False, 0.0, 0.0)
        return self._observe(*self._sense())

    def step(self, action, dt: float = 0.1) -> tuple[MujocoObservation, list]:
        """Apply ``action`` = [accel, steer_rate] for ``dt`` seconds (a multiple of the substep)."""
        self._check_step(dt)
        a = np.asarray(action, float).reshape(-1)
        if a.shape != (2,) or not np.all(np.isfinite(a)):
            raise ValueError(
                f"action must be two finite numbers [accel, steer_rate], got {action!r}"
            )
        mj, m, d, ids = self.mj, self.model, self.data, self.scene.ids
        n = max(1, int(round(dt / self.config.plant.substep_s)))
        meas: list[Measurement] = []
        imu: list[ImuSample] = []
        new = []
        skidding, a_lat, slide = False, 0.0, 0.0
        for _ in range(n):
            rolling = self._set_friction()
            x = self.plant.x
            spin = d.qvel[ids["spin_v"]]
            ctrl, damping = self.driver.controls(a, x[3], spin, rolling)
            d.ctrl[ids["act_steer"] + ids["act_torque"]] = ctrl
            m.dof_damping[ids["spin_v"]] = damping
            for _ in range(self._per_substep):
                mj.mj_step(m, d)
            self.plant.k += 1
            self.plant.x = self._state()
            slide, a_lat = self._slip()
            skidding = abs(slide) > self.settings.skid_slip_m_s and self.plant.x[3] > 0.3
            ms, ims = self._sense()
            meas += ms
            imu += ims
            new.extend(self._check(skidding, a_lat, self._ground))
            if self.done:
                break
        self.truth = self._truth(skidding, a_lat, slide)
        self.events.extend(new)
        return self._observe(meas, imu), new

    # -- internals
    def _state(self) -> np.ndarray:
        d, ids = self.data, self.scene.ids
        q, v = ids["free_q"], ids["free_v"]
        w, qx, qy, qz = d.qpos[q + 3 : q + 7]
        yaw = math.atan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
        vel = d.qvel[v : v + 3]
        fwd = float(vel[0] * math.cos(yaw) + vel[1] * math.sin(yaw))
        steer = float(np.mean(d.qpos[ids["steer_q"]]))
        return np.array([d.qpos[q], d.qpos[q + 1], yaw, fwd, steer])

    def _attitude(self) -> tuple[float, float]:
        R = self.data.xmat[self.scene.ids["car_body"]].reshape(3, 3)
        roll = math.atan2(R[2, 1], R[2, 2])
        pitch = -math.asin(float(np.clip(R[2, 0], -1, 1)))
        return roll, pitch

    def _slip(self) -> tuple[float, float]:
        """(side slip speed at the rear axle, lateral acceleration v * yaw rate)."""
        d, ids = self.data, self.scene.ids
        v = ids["free_v"]
        yaw = self.plant.x[2]
        vel = d.qvel[v : v + 3]
        side = float(-vel[0] * math.sin(yaw) + vel[1] * math.cos(yaw))
        yaw_rate = float(d.qvel[v + 5])
        return side, float(self.plant.x[3] * yaw_rate)

    def _set_friction(self) -> np.ndarray:
        """Friction of each tyre from the material under it; returns their rolling resistance."""
        m, d, ids = self.model, self.data, self.scene.ids
        rolling = np.zeros(4)
        for i, (g, b) in enumerate(zip(ids["tyres"], ids["wheel_bodies"], strict=True)):
            px, py = d.xpos[b, 0], d.xpos[b, 1]
            mat = self.world.physics_at(px, py)
            m.geom_friction[g, 0] = max(mat.mu, 0.02)
            rolling[i] = mat.rolling
        return rolling

    def _sense(self) -> tuple[list[Measurement], list[ImuSample]]:
        k = self.plant.k
        gp, hp, sp, ip = self._periods
        due = [p and k % p == 0 for p in (gp, hp, sp, ip)]
        meas: list[Measurement] = []
        imu: list[ImuSample] = []
        ps, r, x, t = self.config.plant, self._r_sensor, self.plant.x, round(self.plant.t, 9)
        if any(due):
            mx = my = myaw = ms = mroll = mpitch = None
            if due[0]:
                mx = float(x[0] + r.normal(0.0, ps.gnss_std_m))
                my = float(x[1] + r.normal(0.0, ps.gnss_std_m))
            if due[1]:
                myaw = float(math.remainder(x[2] + r.normal(0.0, ps.heading_std_rad), 2 * math.pi))
            if due[2]:
                spin = self.data.qvel[self.scene.ids["spin_v"][2:]]
                wheel = float(np.mean(spin)) * self.settings.car.wheel_radius_m
                ms = float(max(0.0, wheel + r.normal(0.0, ps.speed_std)))
            if due[3]:
                roll, pitch = self._attitude()
                mroll = roll + float(r.normal(0.0, self.settings.imu_attitude_std_rad))
                mpitch = pitch + float(r.normal(0.0, self.settings.imu_attitude_std_rad))
            meas.append(Measurement(t, mx, my, myaw, ms, mroll, mpitch))
        if due[3]:
            s = self.settings
            sd = self.data.sensordata
            acc = sd[0:3] + r.normal(0.0, s.imu_accel_std, 3)
            imu.append(
                ImuSample(
                    t,
                    float(meas[-1].roll),
                    float(meas[-1].pitch),
                    float(sd[5] + r.normal(0.0, s.imu_gyro_std)),
                    (float(acc[0]), float(acc[1]), float(acc[2])),
                )
            )
        return meas, imu

    def _truth(self, skidding: bool, a_lat: float, slide: float) -> MujocoTruth:
        g = self._ground
        roll, pitch = self._attitude()
        z = float(self.data.qpos[self.scene.ids["free_q"] + 2])
        return MujocoTruth(
            self.plant.x.copy(), None, g.name, g.mu, g.traction, skidding, a_lat, slide,
            self.plant.t, roll=roll, pitch=pitch, z=z, render=self.render_labels,
        )  # fmt: skip

    def _render(self, kind: str) -> np.ndarray:
        if self._renderer is None:
            cam = self.config.camera
            try:
                self._renderer = self.mj.Renderer(self.model, cam.height, cam.width)
            except Exception as exc:
                raise RendererUnavailable(
                    f"MuJoCo could not start an offscreen renderer ({exc}); install an EGL "
                    "driver (Mesa) or set MUJOCO_GL=osmesa with libosmesa installed."
                ) from exc
        r = self._renderer
        if kind == "depth":
            r.enable_depth_rendering()
        elif kind == "seg":
            r.enable_segmentation_rendering()
        r.update_scene(self.data, camera=self.scene.ids["camera"])
        out = r.render()
        r.disable_depth_rendering()
        r.disable_segmentation_rendering()
        return out

    def render_labels(self) -> np.ndarray:
        """Per-pixel class ids of what the camera sees now (a segmentation and a depth render)."""
        seg = self._render("seg")
        depth = self._render("depth")
        cid = self.scene.ids["camera"]
        return label_image(
            seg, depth, self.scene.geom_class, self.scene.ground,
            self.data.cam_xpos[cid], self.data.cam_xmat[cid], self.fovy_deg,
        )  # fmt: skip

    def _observe(self, meas: list[Measurement], imu: list[ImuSample]) -> MujocoObservation:
        img = None
        if self.config.render_images:
            light = self.lighting
            if self.config.exposure_flicker > 0:
                gain = light.gain * math.exp(
                    self._r_frame.normal(0.0, self.config.exposure_flicker)
                )
                light = replace(light, gain=gain)
            img = photometric(self._render("rgb"), light, self._r_frame)
        return MujocoObservation(img, meas, self.t, imu)


def photometric(img: np.ndarray, light: Lighting, rng: np.random.Generator) -> np.ndarray:
    """Exposure, white balance, gamma and sensor noise, as the raster camera has them."""
    img = cv2.LUT(np.ascontiguousarray(img), light.lut)
    if light.noise_std > 0:
        noise = rng.normal(0.0, light.noise_std, img.shape[:2]).astype(np.float32)
        img = np.clip(img + noise[..., None], 0, 255).astype(np.uint8)
    return img
