"""``Sim``: a Gymnasium-shaped closed-loop simulator with failure checks.

    sim = Sim("paper_study2", seed=0)
    obs = sim.reset()                         # Observation(image, measurements, t)
    while not sim.done:
        obs, events = sim.step([accel, steer_rate], dt=0.1)

Description: a 1/10 RC car (the kinematic bicycle of ``control/vehicle.py`` plus traction,
skid, delay and noise from ``plant.py``) in a scenario world, seen by its front camera.

Action (clipped to ``VehicleParams``):

    | index | name       | unit   | bounds (defaults)   |
    |-------|------------|--------|---------------------|
    | 0     | accel      | m/s^2  | -4.0 .. 2.5         |
    | 1     | steer_rate | rad/s  | -2.0 .. 2.0         |

Observation (what the robot senses; ``sim.camera`` is the calibrated camera model):

    | field        | content                                                     |
    |--------------|-------------------------------------------------------------|
    | image        | RGB uint8 (H, W, 3), or None with ``render_images=False``   |
    | measurements | ``Measurement`` samples since the last step (GNSS, heading, |
    |              | speed at their own rates), oldest first                      |
    | t            | simulated time (s)                                          |

Truth (``sim.truth``, for logging and evaluation only): the state [x, y, yaw, v, steer] at
the rear axle, the labels of the last frame, the ground material, its mu and traction, the
skid flag and the slide speed.

Start: the scenario's start pose with small seeded offsets (``SimConfig.start_offset_m``,
``start_yaw_deg``); lighting is drawn per run from the seed, exposure flickers per frame.

Termination (``Event.kind``): ``collision`` (footprint touches an obstacle or barrier),
``off_traversable`` (the car's centre enters water or the drop), ``skid_off`` (left
traversable ground while or just after skidding), ``stuck`` (moved less than
``stuck_distance_m`` in ``stuck_time_s``), ``timeout`` and ``goal`` (the car's centre inside
the goal circle; success). ``skid`` (lateral acceleration over mu g) is reported but does not
end the run. Stepping after the end, or before ``reset``, raises a RuntimeError.

Arguments: ``Sim(scenario, seed=0, config=SimConfig())`` where ``scenario`` is a shipped
name, ``random:SEED``, a YAML path or a ``Scenario``. The same seed gives the same run, bit
for bit (each Sim owns its generators; nothing global is drawn).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import StrEnum
from pathlib import Path

import numpy as np

from adverbnav.control.vehicle import NX, Vehicle, VehicleParams
from adverbnav.geometry.camera import Camera, CameraConfig
from adverbnav.messages import Measurement, Observation
from adverbnav.sim.classes import Material
from adverbnav.sim.plant import Plant, PlantConfig
from adverbnav.sim.render import Lighting, RenderConfig, Renderer
from adverbnav.sim.world import Scenario, World, WorldObject, load_scenario

__all__ = ["TERMINAL", "Event", "Sim", "SimConfig", "SimEventKind", "Tracker", "Truth"]


class SimEventKind(StrEnum):
    """What a simulator :class:`Event` reports; all but ``SKID`` end the run."""

    COLLISION = "collision"
    OFF_TRAVERSABLE = "off_traversable"
    SKID = "skid"
    SKID_OFF = "skid_off"
    STUCK = "stuck"
    TIMEOUT = "timeout"
    GOAL = "goal"


TERMINAL = frozenset(SimEventKind) - {SimEventKind.SKID}
"""The event kinds that end a run."""


@dataclass(frozen=True)
class SimConfig:
    """Everything about a run that is not the scenario."""

    camera: CameraConfig = CameraConfig()
    """The robot's front camera."""
    render: RenderConfig = RenderConfig()
    """What the renderer draws."""
    plant: PlantConfig = PlantConfig()
    """Physics and sensors."""
    vehicle: VehicleParams = VehicleParams()
    """Geometry and limits of the car."""
    render_images: bool = True
    """Render a camera frame at every step (False: measurements only, for fast sweeps)."""
    lighting_strength: float = 0.6
    """How far the per-run lighting strays from nominal (0 = always nominal)."""
    image_noise_std: float = 2.0
    """Sensor noise in the images (grey levels)."""
    motion_blur_px: int = 0
    """Length of a horizontal motion-blur kernel applied to every frame (px, 0 = none)."""
    exposure_flicker: float = 0.03
    """Standard deviation of the frame-to-frame exposure gain (relative; auto-exposure)."""
    start_offset_m: float = 0.1
    """Standard deviation of the start position offset (m)."""
    start_yaw_deg: float = 1.5
    """Standard deviation of the start heading offset (deg)."""
    skid_memory_s: float = 2.0
    """Leaving traversable ground within this long after a skid counts as ``skid_off`` (s)."""


@dataclass(frozen=True)
class Event:
    """Something that happened, with when, where and why."""

    kind: SimEventKind
    time: float
    """Simulated time (s)."""
    position: tuple[float, float]
    """Where the car's centre was (m, world frame)."""
    cause: str
    """One sentence on what happened."""

    @property
    def terminal(self) -> bool:
        return self.kind in TERMINAL


@dataclass
class Truth:
    """The true state, for logging and evaluation (never for the navigator)."""

    state: np.ndarray
    """[x, y, yaw, v, steer] at the rear axle."""
    labels: np.ndarray | None
    """Class ids of the last frame."""
    material: str
    """Ground under the car's centre."""
    mu: float
    """Lateral friction of that ground."""
    traction: float
    """Traction (theta) of that ground."""
    skidding: bool
    """Whether the car skidded in the last substep."""
    lateral_accel: float
    """Lateral acceleration asked for by the steering (m/s^2)."""
    slide: float
    """Lateral slide speed (m/s, left positive)."""
    t: float


@dataclass
class Tracker:
    """What the run checks remember between steps: the last skid and where the car was."""

    last_skid: float = -1e9
    skidding: bool = False
    history: list[tuple[float, float, float]] = field(default_factory=list)


class Sim:
    """A closed-loop run in one scenario (see the module docstring)."""

    def __init__(
        self, scenario: str | Path | Scenario, seed: int = 0, config: SimConfig | None = None
    ) -> None:
        self.scenario = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
        self.seed = int(seed)
        self.config = config or SimConfig()
        self.world = World(self.scenario)
        self.camera = Camera(self.config.camera)
        self.vehicle = Vehicle(self.config.vehicle)
        self.renderer = Renderer(self.world, self.camera, self.config.render)
        self._obj_xy = np.array([[o.x, o.y] for o in self.world.objects]).reshape(-1, 2)
        self._obj_r = np.array([o.radius for o in self.world.objects])
        self.plant: Plant | None = None
        self.truth: Truth | None = None
        self.events: list[Event] = []
        self.done = False
        self.lighting = Lighting()

    @property
    def t(self) -> float:
        return self.plant.t if self.plant else 0.0

    @property
    def success(self) -> bool:
        return any(e.kind is SimEventKind.GOAL for e in self.events)

    def reset(self) -> Observation:
        """Start the run again from the scenario's start (with the seed's small offsets)."""
        ss = np.random.SeedSequence([self.seed, 2718])
        r_sensor, r_light, r_start, self._r_frame = (np.random.default_rng(s) for s in ss.spawn(4))
        cfg = self.config
        self.plant = Plant(self.vehicle, cfg.plant, r_sensor)
        x, y, yaw = self.world.start_pose
        x += r_start.normal(0.0, cfg.start_offset_m)
        y += r_start.normal(0.0, cfg.start_offset_m)
        yaw += math.radians(r_start.normal(0.0, cfg.start_yaw_deg))
        x0 = np.zeros(NX)
        x0[:4] = x, y, yaw, self.scenario.start.speed
        self.plant.reset(x0)
        if cfg.lighting_strength > 0:
            self.lighting = Lighting.sample(
                r_light, cfg.lighting_strength, noise_std=cfg.image_noise_std
            )
        else:
            self.lighting = Lighting(noise_std=cfg.image_noise_std)
        self.events = []
        self.done = False
        self._track = Tracker(history=[(0.0, x, y)])
        ground = self._ground = self.world.physics_at(*self._centre())
        self.truth = Truth(
            self.plant.x.copy(), None, ground.name, ground.mu, ground.traction, False, 0.0, 0.0, 0.0
        )
        m = self.plant.sense()
        return self._observe([m] if m else [])

    def _check_step(self, dt: float) -> None:
        """A step needs a reset run that is not over and a positive ``dt`` (one sentence)."""
        if self.plant is None:
            name = type(self).__name__
            raise RuntimeError(f"{name}.step was called before reset(); call reset() first.")
        if self.done:
            raise RuntimeError("The run is over (sim.done); call reset() to start again.")
        if not dt > 0:
            raise ValueError(f"dt must be > 0 seconds, got {dt}.")

    def step(self, action, dt: float = 0.1) -> tuple[Observation, list[Event]]:
        """Apply ``action`` = [accel, steer_rate] for ``dt`` seconds (a multiple of the substep)."""
        self._check_step(dt)
        plant = self.plant
        plant.command(np.asarray(action, float))
        n = max(1, int(round(dt / plant.config.substep_s)))
        meas: list[Measurement] = []
        new: list[Event] = []
        info = None
        for _ in range(n):
            ground = self._ground
            info = plant.substep(ground)
            m = plant.sense()
            if m is not None:
                meas.append(m)
            new.extend(self._check(info.skidding, info.lateral_accel, ground))
            if self.done:
                break
        assert info is not None
        ground = self._ground
        self.truth = Truth(
            plant.x.copy(),
            None,
            ground.name,
            ground.mu,
            ground.traction,
            info.skidding,
            info.lateral_accel,
            plant.slide,
            plant.t,
        )
        self.events.extend(new)
        return self._observe(meas), new

    # -- internals
    def _centre(self) -> tuple[float, float]:
        x = self.plant.x if self.plant else np.zeros(NX)
        h = 0.5 * self.vehicle.params.wheelbase
        return float(x[0] + h * math.cos(x[2])), float(x[1] + h * math.sin(x[2]))

    def _observe(self, meas: list[Measurement]) -> Observation:
        img = None
        if self.config.render_images:
            s = self.plant.x
            light = self.lighting
            if self.config.exposure_flicker > 0:
                gain = light.gain * math.exp(
                    self._r_frame.normal(0.0, self.config.exposure_flicker)
                )
                light = replace(light, gain=gain)
            frame = self.renderer.render(s[0], s[1], s[2], light, rng=self._r_frame)
            img = frame.image
            self.truth.labels = frame.labels
        return Observation(img, meas, self.t)

    def _event(self, kind: SimEventKind, cause: str) -> Event:
        cx, cy = self._centre()
        if kind in TERMINAL:
            self.done = True
        return Event(kind, round(self.t, 9), (cx, cy), cause)

    def _check(self, skidding: bool, a_lat: float, ground: Material) -> list[Event]:
        out: list[Event] = []
        t = self.t
        tr = self._track
        cx, cy = self._centre()
        v = float(self.plant.x[3])
        if skidding and not tr.skidding:
            out.append(
                self._event(
                    SimEventKind.SKID,
                    f"lateral acceleration {a_lat:.2f} m/s^2 exceeded mu g = {ground.mu * 9.81:.2f} m/s^2 on {ground.name} at {v:.2f} m/s",
                )
            )
        tr.skidding = skidding
        if skidding:
            tr.last_skid = t
        here = self._ground = self.world.physics_at(cx, cy)
        if not here.traversable:
            if t - tr.last_skid <= self.config.skid_memory_s:
                out.append(
                    self._event(
                        SimEventKind.SKID_OFF, f"skidded off into {here.name} at {v:.2f} m/s"
                    )
                )
            else:
                out.append(
                    self._event(
                        SimEventKind.OFF_TRAVERSABLE, f"drove into {here.name} at {v:.2f} m/s"
                    )
                )
            return out
        hit = self._collision(cx, cy)
        if hit is not None:
            out.append(self._event(SimEventKind.COLLISION, f"hit the {hit.kind} at {v:.2f} m/s"))
            return out
        goal = self.world.goal
        if goal is not None and math.hypot(cx - goal[0], cy - goal[1]) <= goal[2]:
            out.append(self._event(SimEventKind.GOAL, "reached the goal region"))
            return out
        sc = self.scenario
        if sc.time_limit_s is not None and t >= sc.time_limit_s - 1e-9:
            out.append(
                self._event(
                    SimEventKind.TIMEOUT, f"no goal within the time limit of {sc.time_limit_s:g} s"
                )
            )
            return out
        if not tr.history or t - tr.history[-1][0] >= 0.5 - 1e-9:
            tr.history.append((t, cx, cy))
            keep = sc.stuck_time_s + 1.0
            while tr.history and t - tr.history[0][0] > keep:
                tr.history.pop(0)
            old = [h for h in tr.history if t - h[0] >= sc.stuck_time_s - 1e-9]
            if old and math.hypot(cx - old[-1][1], cy - old[-1][2]) < sc.stuck_distance_m:
                out.append(
                    self._event(
                        SimEventKind.STUCK,
                        f"moved less than {sc.stuck_distance_m:g} m in {sc.stuck_time_s:g} s on {here.name}",
                    )
                )
        return out

    def _collision(self, cx: float, cy: float) -> WorldObject | None:
        if not len(self._obj_r):
            return None
        p = self.vehicle.params
        reach = 0.5 * math.hypot(p.length, p.width)
        d = np.hypot(self._obj_xy[:, 0] - cx, self._obj_xy[:, 1] - cy)
        yaw = float(self.plant.x[2])
        car = _box(cx, cy, yaw, p.length, p.width)
        for i in np.flatnonzero(d <= self._obj_r + reach):
            o = self.world.objects[int(i)]
            if o.round:
                if _box_circle(car, cx, cy, yaw, p.length, p.width, o.x, o.y, o.radius):
                    return o
            elif _boxes_overlap(car, o.footprint):
                return o
        return None


def _box(cx: float, cy: float, yaw: float, length: float, width: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[length, width], [-length, width], [-length, -width], [length, -width]]) / 2
    return local @ np.array([[c, s], [-s, c]]) + (cx, cy)


def _boxes_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test for two convex quadrilaterals."""
    for poly in (a, b):
        for i in range(4):
            e = poly[(i + 1) % 4] - poly[i]
            axis = np.array([-e[1], e[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def _box_circle(box, cx, cy, yaw, length, width, ox, oy, r) -> bool:
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = ox - cx, oy - cy
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    qx = min(max(lx, -length / 2), length / 2)
    qy = min(max(ly, -width / 2), width / 2)
    return math.hypot(lx - qx, ly - qy) <= r
