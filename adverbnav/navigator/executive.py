"""The executive: follows the Plan leg by leg, turning camera frames into a goal and controls.

Each step (one camera frame, the measurements since the last frame):

    measurements --MHE--> state, traction
    frame --segmenter(queries)--> scores --pool--> class map --landmarks--> leg switch / stop
    scores --bird's-eye grid--> preferred / blocked cells --rays--> goal + path + speed cap
    state, path, cap, traction --NMPC--> Command(accel, steer rate)

The parts are small and separate: the queries (``queries.py``), the goal on the grid
(``goal.py``), the speed cap (``speed.py``) and the landmark that ends a leg
(``landmarks.py``); this module holds the leg state machine (:class:`Status`) and wires them.
A perception, estimation or control failure ends in a safe stop (brake, steering held),
never an exception.

The navigator sees only what a robot would: frames, measurements, its camera calibration and
the Plan. It never imports the simulator.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from adverbnav.control.mhe import Mhe, MheSettings
from adverbnav.control.mpc import Mpc, MpcSettings
from adverbnav.control.vehicle import NU, Vehicle
from adverbnav.errors import reraise_interrupt
from adverbnav.geometry.attitude import AimedCamera, GroundPlane
from adverbnav.geometry.camera import BirdsEyeGrid, Camera
from adverbnav.messages import Command, EventKind, Measurement, NavEvent, NavStep, Status
from adverbnav.navigator import goal, speed
from adverbnav.navigator.goal import GoalSettings
from adverbnav.navigator.landmarks import LandmarkTracker, TrackSettings
from adverbnav.navigator.queries import fallback_terrains, leg_queries, preferred_terrain
from adverbnav.navigator.speed import SpeedSettings
from adverbnav.perception import postprocess
from adverbnav.perception.segmenter import Segmenter
from adverbnav.plan import Leg, Plan

__all__ = ["Navigator", "NavigatorSettings"]


@dataclass(frozen=True)
class NavigatorSettings:
    """How perception becomes a goal, a speed cap and leg switches."""

    dt: float = 0.1
    """Control period (s); one camera frame per step."""
    hazards: tuple[str, ...] = ("drop", "water")
    """Terrains always queried and never driven on, whatever the plan says."""
    obstacles: tuple[str, ...] = ("rock", "orange cone", "barrier")
    """Objects always queried and never driven into: named, they do not pass for road
    (a grey rock on grey asphalt is 'other' only to a model that has seen it as such)."""
    goal: GoalSettings = field(default_factory=GoalSettings)
    """The bird's-eye grid and the goal on it."""
    speed: SpeedSettings = field(default_factory=SpeedSettings)
    """The speed cap."""
    landmarks: TrackSettings = field(default_factory=TrackSettings)
    """Sighting and placing the landmark that ends a leg."""
    attitude_projection: bool = True
    """Where the measurements carry an IMU attitude (roll, pitch), aim the bird's-eye grid
    with it over the ground plane low-passed from it (``geometry.attitude``); without an
    attitude the flat projection stays."""
    terrain_confirm_frames: int = 5
    """Frames in a row a new leg's terrain must be seen before the old one is left."""
    control_failures_to_stop: int = 5
    """Consecutive solver failures that end the run in a safe stop."""
    stop_speed_mps: float = 0.05
    """Speed under which a stop counts as done (m/s)."""
    stop_margin_m: float = 1.5
    """Distance short of the last landmark at which the car should stand (m)."""
    fork_passed_frames: int = 10
    """Frames in a row without a fork after one was seen: the leg's said turn is used up."""


class Navigator:
    """Follows a Plan with a segmenter, the MHE and the NMPC (one ``step`` per frame).

    Assembled from parts: ``camera`` (the robot's calibration), ``segmenter`` (any
    :class:`~adverbnav.perception.segmenter.Segmenter`), ``vehicle`` (the model the MPC and
    MHE share) and, where given, a ready ``mpc`` and ``mhe``. ``check_lookalikes`` off skips
    the landmark look-alike check (for a segmenter handed the true labels).
    """

    def __init__(
        self,
        plan: Plan,
        camera: Camera,
        segmenter: Segmenter,
        settings: NavigatorSettings | None = None,
        vehicle: Vehicle | None = None,
        mpc_settings: MpcSettings | None = None,
        mhe_settings: MheSettings | None = None,
        *,
        mpc: Mpc | None = None,
        mhe: Mhe | None = None,
        check_lookalikes: bool = True,
    ) -> None:
        self.plan = plan
        self.camera = camera
        self.segmenter = segmenter
        self.settings = s = settings or NavigatorSettings()
        self.vehicle = vehicle or Vehicle()
        self.mpc = mpc or Mpc(self.vehicle, mpc_settings or MpcSettings(dt=s.dt))
        self.mhe = mhe or Mhe(self.vehicle, mhe_settings or MheSettings())
        g = s.goal
        self.grid = BirdsEyeGrid(camera, g.x_m, g.y_m, g.resolution_m)
        self.fan = goal.RayFan(self.grid.visible, g)
        params = self.vehicle.params
        front = params.length - 0.5 * (params.length - params.wheelbase)
        self._tracker_args = (camera, segmenter, front, s.landmarks, check_lookalikes)
        self.landmarks = LandmarkTracker(*self._tracker_args)
        self.reset()

    def reset(self, initial_state: np.ndarray | None = None) -> None:
        """Start the plan again from its first leg."""
        self.leg_index = 0
        self.status = Status.DRIVING
        self.failure: str | None = None
        self._u = np.zeros(NU)
        self._state = None if initial_state is None else np.asarray(initial_state, float).copy()
        self._theta = 1.0
        self._last_angle = 0.0
        self._lost_since: float | None = None
        self._control_failures = 0
        self._odometer = 0.0
        self._fallback: list[str] = []
        self._passed: str | None = None
        self._terrain_frames = 0
        self._ground = GroundPlane("under")
        self._attitude_seen = False
        self.landmarks.reset()
        self._later: dict[str, LandmarkTracker] = {}
        self._reset_turn()
        self.mpc.reset()
        self.mhe.reset()

    @property
    def leg(self) -> Leg:
        return self.plan.legs[self.leg_index]

    @property
    def finished(self) -> bool:
        """Stopped at the last landmark or failed: nothing more to drive."""
        return self.status in (Status.STOPPED, Status.FAILED)

    @property
    def odometer(self) -> float:
        """Distance driven since ``reset`` by the estimated speed (m)."""
        return self._odometer

    def queries(self) -> list[str]:
        """Text queries for the current leg (see ``navigator.queries``)."""
        s = self.settings
        later = self._later_landmarks()
        return leg_queries(self.leg, s.hazards, s.obstacles, self._passed, self._fallback, later)

    def _later_landmarks(self) -> list[str]:
        """The landmarks of the legs after this one, in order, each once (not this leg's)."""
        names: list[str] = []
        for leg in self.plan.legs[self.leg_index + 1 :]:
            if leg.until and leg.until != self.leg.until and leg.until not in names:
                names.append(leg.until)
        return names

    def step(self, image: np.ndarray, measurements: list[Measurement], t: float) -> NavStep:
        """One control step on a camera frame and the measurements since the last one."""
        timings: dict[str, float] = {}
        events: list[NavEvent] = []
        clock = time.perf_counter()
        self._estimate(measurements, t, events)
        self._aim_grid(measurements)
        timings["mhe"] = _ms(clock)
        self._odometer += abs(float(self._state[3])) * self.settings.dt
        queries = self.queries()
        leg_now = self.leg_index

        clock = time.perf_counter()
        scores, error = self._segment(image, queries)
        if error is not None:
            return self._fail(error, t, queries, _unseen(image), events, timings)
        timings["segment"] = _ms(clock)

        clock = time.perf_counter()
        pooled = postprocess.pool(scores, frame_shape=np.asarray(image).shape[:2])
        timings["postprocess"] = _ms(clock)

        clock = time.perf_counter()
        try:
            self._check_landmark(image, pooled, queries, t, events)
        except Exception as error:  # the look-alike check asks the segmenter again
            reraise_interrupt(error)
            reason = f"perception failed: {error}"
            return self._fail(reason, t, queries, pooled.class_map, events, timings)
        timings["landmark"] = _ms(clock)

        clock = time.perf_counter()
        cells = self.grid.project(scores)
        timings["grid"] = _ms(clock)

        if self.status is not Status.DRIVING:
            return self._stop_step(t, queries, pooled.class_map, events, timings)

        if leg_now != self.leg_index:  # this frame was segmented for the previous leg
            queries = self.queries()
            scores, error = self._segment(image, queries)
            if error is not None:
                return self._fail(error, t, queries, pooled.class_map, events, timings)
            cells = self.grid.project(scores)
        angle, reach = self._direction(cells, queries)
        if self._fork_event is not None:
            events.append(NavEvent(t, EventKind.FORK, self._fork_event, self.leg_index))
            self._fork_event = None
        lower = pooled.uncertain[int(0.55 * pooled.uncertain.shape[0]) :]
        uncertain_share = float(lower.mean()) if lower.size else 0.0
        lost_for = self._lost_for(reach, t, events)
        if speed.lost_too_long(lost_for, self.settings.speed):
            detail = f"'{self._terrain_words()}' not seen for {lost_for:.1f} s: safe stop"
            reason = "preferred terrain lost"
            return self._fail(reason, t, queries, pooled.class_map, events, timings, detail)
        self._last_angle = angle
        g = self.settings.goal
        distance = speed.goal_distance(reach, g.min_reach_m, g.max_goal_m)
        cap = speed.speed_cap(
            self.leg.speed, angle, distance, uncertain_share, lost_for, self.settings.speed
        )
        goal_vehicle = speed.goal_point(angle, distance)

        clock = time.perf_counter()
        path_world = goal.arc_path(self._state, angle, goal_vehicle)
        solution = self.mpc.step(self._state, path_world, cap, self._theta)
        timings["mpc"] = _ms(clock)
        if solution.ok:
            self._control_failures = 0
        else:
            self._control_failures += 1
            events.append(NavEvent(t, EventKind.SOLVER_FAILURE, solution.status, self.leg_index))
            if self._control_failures >= self.settings.control_failures_to_stop:
                reason = f"control failed: {solution.status}"
                return self._fail(reason, t, queries, pooled.class_map, events, timings)
        self._u = np.asarray(solution.u, dtype=float)
        return self._result(cap, path_world[-1].copy(), pooled.class_map, queries, events, timings)

    # ------------------------------------------------------------------ voice
    def hold(self) -> bool:
        """Brake at once and stand, the plan kept (a spoken stop); False when not driving."""
        if self.status is not Status.DRIVING:
            return False
        self.status = Status.HELD
        self._u = np.array([-self.vehicle.params.max_brake, 0.0])
        return True

    def release(self) -> bool:
        """Drive on after ``hold``; False when the navigator was not held."""
        if self.status is not Status.HELD:
            return False
        self.status = Status.DRIVING
        self._lost_since = None
        return True

    def brake_command(self) -> Command:
        """The command a hold sends (full brake, steering held), before the next frame."""
        return Command(-self.vehicle.params.max_brake, 0.0)

    def amend(self, plan: Plan, leg_index: int) -> None:
        """Drive ``plan`` from leg ``leg_index`` on (a spoken change of plan); a new landmark
        for the current leg starts its sighting afresh."""
        before = self.leg
        self.plan = plan
        self.leg_index = min(max(leg_index, 0), len(plan.legs) - 1)
        if self.leg.until != before.until:
            self.landmarks.reset()
        self._fallback = []

    # ------------------------------------------------------------------ perception
    def _segment(self, image: np.ndarray, queries: list[str]) -> tuple[np.ndarray, str | None]:
        """(scores, None), or (empty, the reason) when the segmenter fails or answers badly."""
        try:
            scores = self.segmenter.segment(image, queries)
        except Exception as error:  # a backend failing must end in a safe stop, not a crash
            reraise_interrupt(error)
            return np.zeros(0), f"perception failed: {error}"
        if scores.shape[0] != len(queries) or not np.all(np.isfinite(scores)):
            return np.zeros(0), "perception returned invalid scores"
        return scores, None

    def _direction(self, cells: np.ndarray, queries: list[str]) -> tuple[float, float]:
        """(angle, reach) of the goal on the preferred terrain, or on the previous leg's
        terrain while the new one is not (yet, or no longer) in steady view."""
        g = self.settings.goal
        speed_now = max(float(self._state[3]), 0.0)
        terrain = preferred_terrain(self.leg)
        preferred = goal.wins(cells, list(range(len(terrain))))
        angles = self.fan.angles
        reaches = self.fan.reaches(preferred)
        turn = self._pending_turn(reaches, speed_now)
        angle, reach = goal.choose_direction(reaches, angles, self._last_angle, speed_now, g, turn)
        seen = reach >= g.min_reach_m
        self._terrain_frames = self._terrain_frames + 1 if seen else 0
        if self._fallback and self._terrain_frames < self.settings.terrain_confirm_frames:
            fallback = [queries.index(f) for f in self._fallback]
            old = goal.wins(cells, fallback + list(range(len(terrain))))
            old_angle, old_reach = goal.choose_direction(
                self.fan.reaches(old), angles, self._last_angle, speed_now, g, turn
            )
            if old_reach >= g.min_reach_m or not seen:
                angle, reach = old_angle, old_reach
        return angle, reach

    def _pending_turn(self, reaches: np.ndarray, speed_now: float) -> str | None:
        """The leg's said turn while it is still to be taken: it holds from the first frame
        that sees the leg's next fork until ``fork_passed_frames`` frames in a row see none."""
        if self.leg.turn is None or self._turn_done:
            return None
        if goal.fork_branches(reaches, speed_now, self.settings.goal):
            if not self._at_fork:
                self._fork_event = f"took the {self.leg.turn} branch at the fork (as said)"
            self._at_fork = True
            self._no_fork_frames = 0
        elif self._at_fork:
            self._no_fork_frames += 1
            if self._no_fork_frames >= self.settings.fork_passed_frames:
                self._turn_done = True
        return self.leg.turn

    def _reset_turn(self) -> None:
        self._turn_done = False
        self._at_fork = False
        self._no_fork_frames = 0
        self._fork_event: str | None = None

    def _lost_for(self, reach: float, t: float, events: list[NavEvent]) -> float | None:
        """How long the preferred terrain has been out of view (s); None while it is in view."""
        words = self._terrain_words()
        if reach >= self.settings.goal.min_reach_m:
            if self._lost_since is not None:
                self._lost_since = None
                detail = f"'{words}' back in view"
                events.append(NavEvent(t, EventKind.TERRAIN_FOUND, detail, self.leg_index))
            return None
        if self._lost_since is None:
            self._lost_since = t
            detail = f"'{words}' not in view"
            events.append(NavEvent(t, EventKind.TERRAIN_LOST, detail, self.leg_index))
        return t - self._lost_since

    # ------------------------------------------------------------------ estimation
    def _estimate(self, measurements: list[Measurement], t: float, events: list[NavEvent]) -> None:
        merged = _merge(measurements, t)
        if self._state is None:
            if merged.x is None or merged.y is None or merged.yaw is None:
                self._state = np.zeros(5)
            else:
                self._state = np.array([merged.x, merged.y, merged.yaw, merged.speed or 0.0, 0.0])
        estimate = self.mhe.step(merged, self._u, self.settings.dt)
        if estimate.ok and np.all(np.isfinite(estimate.state)):
            self._state = np.asarray(estimate.state, dtype=float)
            self._theta = float(np.clip(estimate.theta, 0.2, 1.5))
        else:
            events.append(NavEvent(t, EventKind.ESTIMATOR_FAILURE, estimate.status, self.leg_index))
            self._state = self.vehicle.step(self._state, self._u, self._theta, self.settings.dt)

    def _aim_grid(self, measurements: list[Measurement]) -> None:
        """Feed the IMU attitudes to the ground-plane estimate and re-aim the grid and the
        landmark sightings with the newest one (the body pitches on its springs; the flat
        projection takes that for distance)."""
        if not self.settings.attitude_projection:
            return
        yaw = float(self._state[2])
        latest = None
        for m in measurements:
            if m.roll is not None and m.pitch is not None:
                self._ground.update(m.t, m.roll, m.pitch, yaw)
                latest = m
        if latest is not None:
            normal = self._ground.normal(yaw)
            self.grid.set_attitude(latest.roll, latest.pitch, normal)
            aimed = AimedCamera(self.camera, latest.roll, latest.pitch, normal)
            for tracker in (self.landmarks, *self._later.values()):
                tracker.camera = aimed
            self._attitude_seen = True

    # ------------------------------------------------------------------ legs
    def _check_landmark(
        self,
        image: np.ndarray,
        pooled: postprocess.PooledResult,
        queries: list[str],
        t: float,
        events: list[NavEvent],
    ) -> None:
        """Sight the leg's landmark, then end the leg once the car has driven level with it
        (the last leg: stop short of it by ``stop_margin_m`` plus the braking distance)."""
        leg = self.leg
        if not leg.until or self.status is not Status.DRIVING:
            return
        index = queries.index(leg.until)
        seen = self.landmarks.update(image, pooled, index, leg.until, self._odometer)
        if seen is not None:
            events.append(
                NavEvent(t, EventKind.LANDMARK, leg.until, self.leg_index, seen.distance_m)
            )
        remaining = self.landmarks.remaining(self._odometer)
        if remaining is None:
            self._look_ahead(image, pooled, queries, t, events)
            return
        if self.leg_index + 1 < len(self.plan.legs):
            if remaining <= 0.0:
                self._next_leg(t, events)
            return
        braking = speed.braking_distance(
            float(self._state[3]), self.vehicle.params.max_brake, self._theta
        )
        if remaining <= braking + self.settings.stop_margin_m:
            self.status = Status.STOPPING
            events.append(NavEvent(t, EventKind.STOP, f"reached '{leg.until}'", self.leg_index))

    def _look_ahead(
        self,
        image: np.ndarray,
        pooled: postprocess.PooledResult,
        queries: list[str],
        t: float,
        events: list[NavEvent],
    ) -> None:
        """While this leg's landmark is unsighted, watch for the later legs' landmarks; one
        sighted first means this leg's landmark was missed (or never there): skip to its leg,
        so a route that names a landmark in passing still stops at its last one."""
        for name in self._later_landmarks():
            tracker = self._later.setdefault(name, LandmarkTracker(*self._tracker_args))
            seen = tracker.update(image, pooled, queries.index(name), name, self._odometer)
            if seen is None:
                continue
            target = next(
                j for j in range(self.leg_index + 1, len(self.plan.legs))
                if self.plan.legs[j].until == name
            )  # fmt: skip
            missed = self.leg.until
            detail = (
                f"'{name}' (leg {target + 1}) seen before '{missed}' (leg {self.leg_index + 1}): "
                f"skipping to leg {target + 1}"
            )
            self._next_leg(t, events, to=target, tracker=tracker)
            events.append(NavEvent(t, EventKind.SKIP_AHEAD, detail, self.leg_index))
            events.append(NavEvent(t, EventKind.LANDMARK, name, self.leg_index, seen.distance_m))
            return

    def _next_leg(
        self,
        t: float,
        events: list[NavEvent],
        to: int | None = None,
        tracker: LandmarkTracker | None = None,
    ) -> None:
        """Switch to leg ``to`` (default: the next); ``tracker`` has already sighted its landmark."""
        previous = preferred_terrain(self.leg)
        self._passed = self.leg.until
        self._terrain_frames = 0
        self.leg_index = self.leg_index + 1 if to is None else to
        self._fallback = fallback_terrains(previous, self.leg)
        if tracker is None:
            self.landmarks.reset()
        else:
            self.landmarks = tracker
        self._later = {n: k for n, k in self._later.items() if n in self._later_landmarks()}
        self._reset_turn()
        self._lost_since = None
        detail = self.leg.readback(self.leg_index + 1)
        events.append(NavEvent(t, EventKind.LEG_SWITCH, detail, self.leg_index))

    # ------------------------------------------------------------------ stopping
    def _result(
        self,
        cap: float,
        goal_world: np.ndarray | None,
        class_map: np.ndarray,
        queries: list[str],
        events: list[NavEvent],
        timings: dict[str, float],
    ) -> NavStep:
        command = Command(float(self._u[0]), float(self._u[1]))
        return NavStep(
            command=command, leg=self.leg_index, speed_cap=cap, state=self._state.copy(),
            theta=self._theta, goal_world=goal_world, class_map=class_map, queries=queries,
            status=self.status, failure=self.failure, events=events, timings_ms=timings,
        )  # fmt: skip

    def _stop_step(
        self,
        t: float,
        queries: list[str],
        class_map: np.ndarray,
        events: list[NavEvent],
        timings: dict[str, float],
    ) -> NavStep:
        """Brake with the steering held; ``STOPPED`` once standing still."""
        params = self.vehicle.params
        speed_now = float(self._state[3]) if self._state is not None else 0.0
        self._u = np.array([-min(params.max_brake, max(speed_now, 0.0) / self.settings.dt), 0.0])
        if abs(speed_now) < self.settings.stop_speed_mps and self.status is Status.STOPPING:
            self.status = Status.STOPPED
            events.append(NavEvent(t, EventKind.STOPPED, "standing still", self.leg_index))
        return self._result(0.0, None, class_map, queries, events, timings)

    def _fail(
        self,
        reason: str,
        t: float,
        queries: list[str],
        class_map: np.ndarray,
        events: list[NavEvent],
        timings: dict[str, float],
        detail: str | None = None,
    ) -> NavStep:
        """End the run in a safe stop with ``reason``."""
        self.status = Status.FAILED
        self.failure = reason
        detail = detail or reason + ": safe stop"
        events.append(NavEvent(t, EventKind.FAILURE, detail, self.leg_index))
        return self._stop_step(t, queries, class_map, events, timings)

    def _terrain_words(self) -> str:
        return " or ".join(self.leg.terrain) or preferred_terrain(self.leg)[0]


def _unseen(image: np.ndarray) -> np.ndarray:
    """A class map of the frame's size with every pixel uncertain (-1): nothing was seen."""
    return np.full(np.asarray(image).shape[:2], -1, np.int16)


def _merge(measurements: list[Measurement], t: float) -> Measurement:
    """The newest value of each field among the measurements since the last step."""
    fields = {"x": None, "y": None, "yaw": None, "speed": None}
    for m in measurements:
        for name in fields:
            value = getattr(m, name)
            if value is not None:
                fields[name] = value
    return Measurement(t=t, **fields)


def _ms(start: float) -> float:
    return (time.perf_counter() - start) * 1e3
