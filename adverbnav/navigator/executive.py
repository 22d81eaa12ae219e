"""The executive: follows the Plan leg by leg, turning camera frames into a goal and controls.

Each step (one camera frame, the measurements since the last frame):

    measurements --MHE--> state, traction
    frame --segmenter(queries)--> scores --pool--> class map --landmarks--> leg switch / stop
    scores --bird's-eye grid--> preferred / blocked cells --rays--> goal + path + speed cap
    state, path, cap, traction --NMPC--> Command(accel, steer rate)

The parts are small and separate: the settings (``settings.py``), the state estimate
(``estimate.py``), the queries (``queries.py``), the goal on the grid (``goal.py``), the way to
drive this frame (``heading.py``), the leg's said turn (``turns.py``), the speed cap
(``speed.py``) and the landmark that ends a leg (``landmarks.py``); this module holds the leg
state machine (:class:`Status`) and wires them.
A perception, estimation or control failure ends in a safe stop (brake, steering held),
never an exception.

The navigator sees only what a robot would: frames, measurements, its camera calibration and
the Plan. It never imports the simulator.
"""

from __future__ import annotations

import time
from concurrent import futures
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from adverbnav.control.mhe import Mhe, MheSettings
from adverbnav.control.mpc import Mpc, MpcSettings
from adverbnav.control.vehicle import NU, Vehicle
from adverbnav.errors import reraise_interrupt
from adverbnav.geometry.camera import BirdsEyeGrid, Camera
from adverbnav.messages import Command, EventKind, Measurement, NavEvent, NavStep, Status
from adverbnav.navigator import goal, speed
from adverbnav.navigator.estimate import StateEstimate
from adverbnav.navigator.heading import Heading
from adverbnav.navigator.landmarks import LandmarkTracker, LookAhead
from adverbnav.navigator.queries import (
    fallback_terrains,
    later_landmarks,
    leg_queries,
    preferred_terrain,
    terrain_words,
)
from adverbnav.navigator.settings import NavigatorSettings
from adverbnav.navigator.turns import TurnWatch
from adverbnav.perception import postprocess
from adverbnav.perception.segmenter import Segmenter
from adverbnav.plan import Leg, Plan

__all__ = ["Navigator", "NavigatorSettings"]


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
        tracker_args = (camera, segmenter, front, s.landmarks, check_lookalikes)
        self.landmarks = LandmarkTracker(*tracker_args)
        ahead_args = (camera, segmenter, front, s.landmarks.look_ahead(), check_lookalikes)
        self.later = LookAhead(lambda: LandmarkTracker(*ahead_args))
        self.estimate = StateEstimate(self.vehicle, self.mhe, s.dt, s.attitude_projection)
        self.turns = TurnWatch(s.fork_passed_frames, g)
        self.heading = Heading(self.fan, g, s.terrain_confirm_frames, self.turns)
        self._worker = ThreadPoolExecutor(1, thread_name_prefix="segmenter")
        self.reset()

    def reset(self, initial_state: np.ndarray | None = None) -> None:
        """Start the plan again from its first leg."""
        self.leg_index = 0
        self.status = Status.DRIVING
        self.failure: str | None = None
        self._u = np.zeros(NU)
        self._control_failures = 0
        self._odometer = 0.0
        self._fallback: list[str] = []
        self._passed: str | None = None
        self.landmarks.reset()
        self.later.reset()
        self.turns.reset()
        self.heading.reset()
        self.mpc.reset()
        self.estimate.reset(initial_state)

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
        later = later_landmarks(self.plan, self.leg_index)
        return leg_queries(self.leg, s.hazards, s.obstacles, self._passed, self._fallback, later)

    def close(self) -> None:
        """Wait for the segmentation worker and stop it (call before closing the segmenter)."""
        self._worker.shutdown(wait=True)

    def _estimate(
        self, measurements: list[Measurement], t: float, events: list[NavEvent], timings: dict
    ) -> None:
        """The MHE's state and traction, the grid and the sightings aimed by the IMU."""
        clock = time.perf_counter()
        failure = self.estimate.update(measurements, self._u, t)
        if failure is not None:
            events.append(NavEvent(t, EventKind.ESTIMATOR_FAILURE, failure, self.leg_index))
        aimed = self.estimate.aim(self.grid, self.camera, measurements)
        if aimed is not None:
            for tracker in (self.landmarks, *self.later.trackers.values()):
                tracker.camera = aimed
        timings["mhe"] = _ms(clock)
        self._odometer += abs(float(self.estimate.state[3])) * self.settings.dt

    def step(self, image: np.ndarray, measurements: list[Measurement], t: float) -> NavStep:
        """One control step on a camera frame and the measurements since the last one."""
        timings: dict[str, float] = {}
        events: list[NavEvent] = []
        queries = self.queries()
        leg_now = self.leg_index
        segmented = self._worker.submit(self._segment, image, queries, timings)  # beside the MHE
        try:
            self._estimate(measurements, t, events, timings)
            scores, error = segmented.result()
        except BaseException:  # Ctrl-C: never leave the worker inside the segmenter
            futures.wait([segmented])
            raise
        if error is not None:
            unseen = np.full(np.asarray(image).shape[:2], -1, np.int16)  # nothing was seen
            return self._fail(error, t, queries, unseen, events, timings)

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
            scores, error = self._segment(image, queries, {})
            if error is not None:
                return self._fail(error, t, queries, pooled.class_map, events, timings)
            cells = self.grid.project(scores)
        state = self.estimate.state
        speed_now = float(state[3])
        angle, reach = self.heading.choose(cells, self.leg, queries, self._fallback, speed_now)
        note = self.turns.take_note()
        if note is not None:
            events.append(NavEvent(t, EventKind.FORK, note, self.leg_index))
        uncertain_share = speed.near_uncertainty(pooled.uncertain)
        lost_for = self.heading.lost_for(reach, t, terrain_words(self.leg), self.leg_index, events)
        if speed.lost_too_long(lost_for, self.settings.speed):
            detail = f"'{terrain_words(self.leg)}' not seen for {lost_for:.1f} s: safe stop"
            reason = "preferred terrain lost"
            return self._fail(reason, t, queries, pooled.class_map, events, timings, detail)
        self.heading.last_angle = angle
        g = self.settings.goal
        distance = speed.goal_distance(reach, g.min_reach_m, g.max_goal_m)
        cap = speed.speed_cap(
            self.leg.speed, angle, distance, uncertain_share, lost_for, self.settings.speed
        )
        goal_vehicle = speed.goal_point(angle, distance)

        clock = time.perf_counter()
        path_world = goal.arc_path(state, angle, goal_vehicle)
        solution = self.mpc.step(state, path_world, cap, self.estimate.theta)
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
        self.heading.lost_since = None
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
    def _segment(
        self, image: np.ndarray, queries: list[str], timings: dict[str, float]
    ) -> tuple[np.ndarray, str | None]:
        """(scores, None), or (empty, the reason) when the segmenter fails or answers badly;
        the time it took goes to ``timings['segment']``."""
        clock = time.perf_counter()
        try:
            scores = self.segmenter.segment(image, queries)
        except Exception as error:  # a backend failing must end in a safe stop, not a crash
            reraise_interrupt(error)
            return np.zeros(0), f"perception failed: {error}"
        timings["segment"] = _ms(clock)
        if scores.shape[0] != len(queries) or not np.all(np.isfinite(scores)):
            return np.zeros(0), "perception returned invalid scores"
        return scores, None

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
            float(self.estimate.state[3]), self.vehicle.params.max_brake, self.estimate.theta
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
        names = later_landmarks(self.plan, self.leg_index)
        found = self.later.watch(image, pooled, queries, names, self._odometer)
        if found is None:
            return
        name, tracker, seen = found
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
        self.leg_index = self.leg_index + 1 if to is None else to
        self._fallback = fallback_terrains(previous, self.leg)
        if tracker is None:
            self.landmarks.reset()
        else:
            self.landmarks = tracker
        self.later.keep(later_landmarks(self.plan, self.leg_index))
        self.turns.reset()
        self.heading.new_leg()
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
            command=command, leg=self.leg_index, speed_cap=cap, state=self.estimate.state.copy(),
            theta=self.estimate.theta, goal_world=goal_world, class_map=class_map, queries=queries,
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
        state = self.estimate.state
        speed_now = float(state[3]) if state is not None else 0.0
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


def _ms(start: float) -> float:
    return (time.perf_counter() - start) * 1e3
