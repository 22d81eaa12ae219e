"""The executive: follows the Plan leg by leg, turning camera frames into a goal and controls.

Each step (one camera frame, the measurements since the last frame):

    measurements --MHE--> state, traction
    frame --segmenter(queries)--> scores --pool--> class map --landmarks--> leg switch / stop
    scores --bird's-eye grid--> preferred / blocked cells --rays--> goal + path + speed cap
    state, path, cap, traction --NMPC--> (accel, steer rate)

The queries are the current leg's terrains (or a generic ``road`` when the leg names none),
its avoid list, the hazards and obstacles never driven into, the landmark that ends it, and
``other``. The goal lies far along the preferred terrain inside a forward sector, next to the
previous goal direction, with the car's half width kept clear of everything else. The speed
cap is the leg's speed, lowered where the path curves more than the lateral-acceleration limit
allows, where the preferred terrain is uncertain, and when it has not been seen for a while
(then a safe stop).

The navigator sees only what a robot would: frames, measurements, its camera calibration and
the Plan. It never imports the simulator.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import cv2
import numpy as np

from adverbnav.control.mhe import Mhe, MheSettings
from adverbnav.control.mpc import Mpc, MpcSettings
from adverbnav.control.vehicle import NU, Measurement, Vehicle
from adverbnav.geometry.camera import BirdsEyeGrid, Camera
from adverbnav.perception import postprocess
from adverbnav.perception.landmarks import (
    LandmarkDetector,
    LandmarkEvent,
    LandmarkSettings,
    LookalikeCheck,
    Sighting,
    find_blob,
)
from adverbnav.perception.segmenter import Segmenter, TruthAware
from adverbnav.plan import Leg, Plan

__all__ = ["NavEvent", "NavStep", "Navigator", "NavigatorSettings"]

GENERIC_TERRAIN = "road"
OTHER = "other"


@dataclass(frozen=True)
class NavigatorSettings:
    """How perception becomes a goal and a speed cap."""

    dt: float = 0.1
    """Control period (s); one camera frame per step."""
    hazards: tuple[str, ...] = ("drop", "water")
    """Terrains always queried and never driven on, whatever the plan says."""
    obstacles: tuple[str, ...] = ("rock", "orange cone", "barrier")
    """Objects always queried and never driven into: named, they do not pass for road
    (a grey rock on grey asphalt is 'other' only to a model that has seen it as such)."""
    grid_x_m: tuple[float, float] = (0.0, 10.0)
    """Forward extent of the bird's-eye grid (m, vehicle frame)."""
    grid_y_m: tuple[float, float] = (-6.0, 6.0)
    """Lateral extent of the bird's-eye grid (m, left positive)."""
    grid_resolution_m: float = 0.1
    """Cell size of the bird's-eye grid (m)."""
    sector_half_angle_deg: float = 60.0
    """Half opening of the forward sector searched for the goal (deg)."""
    n_rays: int = 41
    """Rays cast across the sector."""
    clearance_m: float = 0.25
    """Clearance kept from non-preferred cells on each side of the path (m)."""
    hole_m: float = 0.2
    """Holes in the preferred terrain up to about twice this wide are closed (m): markings."""
    min_reach_m: float = 1.2
    """A ray shorter than this does not count as seeing the preferred terrain (m)."""
    max_goal_m: float = 7.0
    """Farthest goal distance (m)."""
    open_reach_m: float = 4.0
    """Fans open this far count as equally good; then the previous direction decides (m)."""
    near_field_m: float = 1.0
    """Cells nearer than this, under the car's hood, are taken as the terrain it is on (m)."""
    turn_penalty_per_rad: float = 1.5
    """Reach (m) a ray gives up per radian it turns away from the previous goal direction."""
    lookahead_m: float = 1.2
    """Goal distance at standstill (m)."""
    lookahead_s: float = 1.0
    """Goal distance added per m/s of speed (s)."""
    lateral_accel_mps2: float = 3.5
    """Lateral acceleration the speed cap allows on the goal arc (m/s^2, nominal ground)."""
    uncertain_share: float = 0.35
    """Share of uncertain pixels in the lower image above which the cap is lowered."""
    uncertain_factor: float = 0.7
    """Factor on the cap where the preferred terrain is uncertain."""
    terrain_confirm_frames: int = 5
    """Frames in a row a new leg's terrain must be seen before the old one is left."""
    lost_slow_after_s: float = 1.0
    """Preferred terrain unseen this long: drive at ``lost_factor`` of the cap (s)."""
    lost_stop_after_s: float = 5.0
    """Preferred terrain unseen this long: safe stop (s)."""
    lost_factor: float = 0.5
    """Factor on the cap while the preferred terrain is lost."""
    control_failures_to_stop: int = 5
    """Consecutive solver failures that end the run in a safe stop."""
    stop_speed_mps: float = 0.05
    """Speed under which a stop counts as done (m/s)."""
    stop_margin_m: float = 1.5
    """Distance short of the last landmark at which the car should stand (m)."""
    landmarks: LandmarkSettings = field(
        default_factory=lambda: LandmarkSettings(min_pixels=60, k=3, m=5, max_distance_m=60.0)
    )
    """Landmark detection: a blob big enough to be near (its ground distance is a poor
    guess from a camera this low, so the range gate is wide)."""
    landmark_ahead_max_m: float = 15.0
    """A sighted landmark is taken to be at most this far ahead (m); later sightings refine it."""
    landmark_trusted_m: float = 10.0
    """Sightings this near refine where a sighted landmark stands (m)."""
    landmark_sightings: int = 5
    """Latest trusted sightings whose median places a tracked landmark."""


@dataclass(frozen=True)
class NavEvent:
    """Something the navigator decided: a landmark seen, a leg switch, a stop, a failure."""

    t: float
    kind: str
    detail: str
    leg: int
    distance_m: float | None = None


@dataclass(frozen=True)
class NavStep:
    """What one step produced: the command and everything worth logging."""

    u: np.ndarray
    """Command (accel m/s^2, steer rate rad/s)."""
    leg: int
    """Index of the current leg."""
    speed_cap: float
    """Cap handed to the MPC (m/s)."""
    state: np.ndarray
    """Estimated state (x, y, yaw, v, steer)."""
    theta: float
    """Estimated traction."""
    goal_world: np.ndarray | None
    """Goal point in the world frame, None when stopping."""
    class_map: np.ndarray
    """Post-processed class map (index into ``queries``; -1 uncertain)."""
    queries: list[str]
    status: str
    """'driving', 'stopping', 'stopped' or 'failed: <reason>'."""
    events: list[NavEvent]
    timings_ms: dict[str, float]


class Navigator:
    """Follows a Plan with a segmenter, the MHE and the NMPC (one ``step`` per frame)."""

    def __init__(
        self,
        plan: Plan,
        camera: Camera,
        segmenter: Segmenter,
        settings: NavigatorSettings | None = None,
        vehicle: Vehicle | None = None,
        mpc_settings: MpcSettings | None = None,
        mhe_settings: MheSettings | None = None,
    ) -> None:
        self.plan = plan
        self.camera = camera
        self.segmenter = segmenter
        self.settings = settings or NavigatorSettings()
        self.vehicle = vehicle or Vehicle()
        self.mpc = Mpc(self.vehicle, mpc_settings or MpcSettings(dt=self.settings.dt))
        self.mhe = Mhe(self.vehicle, mhe_settings or MheSettings())
        s = self.settings
        self.grid = BirdsEyeGrid(camera, s.grid_x_m, s.grid_y_m, s.grid_resolution_m)
        self._ray_cells = self._build_rays()
        radius = max(1, int(round(s.clearance_m / s.grid_resolution_m)))
        hole = max(1, int(round(s.hole_m / s.grid_resolution_m)))
        self._hole_kernel = cv2.getStructuringElement(
            cv2.MORPH_ELLIPSE, (2 * hole + 1, 2 * hole + 1)
        )
        self._clear_kernel = cv2.getStructuringElement(
            cv2.MORPH_ELLIPSE, (2 * radius + 1, 2 * radius + 1)
        )
        self.reset()

    # ------------------------------------------------------------------ public
    def reset(self, initial_state: np.ndarray | None = None) -> None:
        """Start the plan again from its first leg."""
        self.leg_index = 0
        self.status = "driving"
        self.finished = False
        self._u = np.zeros(NU)
        self._state = None if initial_state is None else np.asarray(initial_state, float).copy()
        self._theta = 1.0
        self._last_angle = 0.0
        self._lost_since: float | None = None
        self._control_failures = 0
        self._detector = self._new_detector()
        self._lookalikes: LookalikeCheck | None = None
        self._landmark_at: float | None = None
        self._sightings: list[float] = []
        self._odometer = 0.0
        self._fallback: list[str] = []
        self._passed: str | None = None
        self._terrain_frames = 0
        self.mpc.reset()
        self.mhe.reset()

    @property
    def leg(self) -> Leg:
        return self.plan.legs[self.leg_index]

    def queries(self) -> list[str]:
        """Text queries for the current leg: terrains, avoid, hazards, obstacles, landmark,
        fallback terrains, 'other'. Hazards (a cliff's drop, water) and obstacles are always
        asked for: a robot never drives into them, and naming them keeps the segmenter from
        calling them road.

        The fallback terrains are the previous leg's, followed until the new leg's terrain
        is in steady view ("after the sculpture take the sandy road": keep to the asphalt
        until the sandy road appears). The landmark just passed stays a query in the next leg,
        so its pixels are not taken for terrain while it is still in view.
        """
        leg = self.leg
        queries = self._preferred_terrain()
        queries += [a for a in leg.avoid if a not in queries]
        queries += [h for h in self.settings.hazards if h not in queries]
        queries += [o for o in self.settings.obstacles if o not in queries]
        if leg.until and leg.until not in queries:
            queries.append(leg.until)
        if self._passed and self._passed not in queries:
            queries.append(self._passed)
        queries += [f for f in self._fallback if f not in queries]
        queries.append(OTHER)
        return queries

    def _preferred_terrain(self) -> list[str]:
        return list(self.leg.terrain) or [GENERIC_TERRAIN]

    def step(
        self,
        image: np.ndarray,
        measurements: list[Measurement],
        t: float,
        truth: tuple[np.ndarray, dict[int, str], dict[str, list[str]]] | None = None,
    ) -> NavStep:
        """One control step. ``truth`` (labels, names, groups) only feeds an oracle segmenter."""
        timings: dict[str, float] = {}
        events: list[NavEvent] = []
        clock = time.perf_counter()
        self._estimate(measurements, t, events)
        timings["mhe"] = _ms(clock)
        self._odometer += abs(float(self._state[3])) * self.settings.dt
        queries = self.queries()
        leg_now = self.leg_index

        clock = time.perf_counter()
        try:
            if truth is not None and isinstance(self.segmenter, TruthAware):
                self.segmenter.provide_truth(*truth)
            scores = self.segmenter.segment(image, queries)
        except Exception as error:  # a backend failing must end in a safe stop, not a crash
            unseen = _unseen(image)
            return self._fail(f"perception failed: {error}", t, queries, unseen, events, timings)
        timings["segment"] = _ms(clock)
        if scores.shape[0] != len(queries) or not np.all(np.isfinite(scores)):
            return self._fail(
                "perception returned invalid scores", t, queries, _unseen(image), events, timings
            )

        clock = time.perf_counter()
        pooled = postprocess.pool(scores)
        timings["postprocess"] = _ms(clock)

        clock = time.perf_counter()
        try:
            self._check_landmark(image, pooled, queries, t, events)
        except Exception as error:  # the look-alike check asks the segmenter again
            reason = f"perception failed: {error}"
            return self._fail(reason, t, queries, pooled.class_map, events, timings)
        timings["landmark"] = _ms(clock)

        clock = time.perf_counter()
        cells = self.grid.project(scores)
        timings["grid"] = _ms(clock)

        if self.status in ("stopping", "stopped") or self.finished:
            return self._stop_step(t, queries, pooled.class_map, events, timings)

        if leg_now != self.leg_index:  # this frame was segmented for the previous leg
            queries = self.queries()
            cells = self.grid.project(self.segmenter.segment(image, queries))
        terrain = self._preferred_terrain()
        preferred = _wins(cells, list(range(len(terrain))))
        angle, reach = self._choose_direction(preferred)
        seen = reach >= self.settings.min_reach_m
        self._terrain_frames = self._terrain_frames + 1 if seen else 0
        if self._fallback and self._terrain_frames < self.settings.terrain_confirm_frames:
            # the new leg's terrain is not (yet, or no longer) in steady view: keep to the old
            fallback = [queries.index(f) for f in self._fallback]
            old = _wins(cells, fallback + list(range(len(terrain))))
            old_angle, old_reach = self._choose_direction(old)
            if old_reach >= self.settings.min_reach_m or not seen:
                angle, reach = old_angle, old_reach
        lower = pooled.uncertain[int(0.55 * pooled.uncertain.shape[0]) :]
        uncertain_share = float(lower.mean()) if lower.size else 0.0
        cap, goal_vehicle = self._speed_cap(angle, reach, uncertain_share, t, events)
        if self.finished:
            return self._stop_step(t, queries, pooled.class_map, events, timings)

        clock = time.perf_counter()
        path_world = self._path_world(angle, goal_vehicle)
        solution = self.mpc.step(self._state, path_world, cap, self._theta)
        timings["mpc"] = _ms(clock)
        if solution.ok:
            self._control_failures = 0
        else:
            self._control_failures += 1
            events.append(NavEvent(t, "solver_failure", solution.status, self.leg_index))
            if self._control_failures >= self.settings.control_failures_to_stop:
                return self._fail(
                    f"control failed: {solution.status}",
                    t,
                    queries,
                    pooled.class_map,
                    events,
                    timings,
                )
        self._u = np.asarray(solution.u, dtype=float)
        return NavStep(
            u=self._u.copy(), leg=self.leg_index, speed_cap=cap, state=self._state.copy(),
            theta=self._theta, goal_world=path_world[-1].copy(), class_map=pooled.class_map,
            queries=queries, status=self.status, events=events, timings_ms=timings,
        )  # fmt: skip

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
            events.append(NavEvent(t, "estimator_failure", estimate.status, self.leg_index))
            self._state = self.vehicle.step(self._state, self._u, self._theta, self.settings.dt)

    # ------------------------------------------------------------------ landmarks
    def _new_detector(self) -> LandmarkDetector:
        return LandmarkDetector(self.settings.landmarks)

    def _lookalike_check(self, landmark: str) -> LookalikeCheck | None:
        """The look-alike check for ``landmark`` (built when the landmark changes); none for a
        segmenter that is handed the true labels, which cannot take one object for another."""
        if isinstance(self.segmenter, TruthAware):
            return None
        if self._lookalikes is None or self._lookalikes.landmark != landmark:
            self._lookalikes = LookalikeCheck(self.segmenter, landmark)
        return self._lookalikes

    def _check_landmark(
        self,
        image: np.ndarray,
        pooled: postprocess.PooledResult,
        queries: list[str],
        t: float,
        events: list[NavEvent],
    ) -> None:
        """Sight the leg's landmark, then end the leg once the car has driven up to it.

        The first sighting must pass the look-alike check (``landmarks.LookalikeCheck``):
        asked beside the other objects the segmenter knows, the landmark must still out-score
        all of them on ``landmarks.min_lead`` of its blob (a blue tent is not a parked car).

        Sightings are placed by their bottom edge only; the navigator does not pass the
        landmark's typical height (``landmarks.typical_height_m``). With it, a blob above the
        horizon gets a distance, and in a study-2 run (seed 1010) such a blob taken for the
        'animal sculpture' 75 m before it was placed 8 m ahead and kept being re-placed a few
        metres ahead as the car drove on, so the leg never ended. The cost: a landmark whose
        base the segmenter misses (a stop sign's pole) is never sighted by the navigator.
        """
        leg = self.leg
        if not leg.until or self.status != "driving":
            return
        index = queries.index(leg.until)
        if self._landmark_at is None:
            lookalikes = self._lookalike_check(leg.until)
            check = None if lookalikes is None else (lambda blob: lookalikes(image, blob))
            seen = self._detector.update(
                pooled.class_map, index, self.camera, pooled.confidence, check=check
            )
            if seen is None:
                return
            events.append(NavEvent(t, "landmark", leg.until, self.leg_index, seen.distance_m))
            self._landmark_at = self._odometer + self._ahead(seen)
            self._sightings = []
        else:
            self._track_landmark(pooled, index)
        remaining = self._landmark_at - self._odometer
        if self.leg_index + 1 < len(self.plan.legs):
            if remaining > 0.0:
                return
            previous = self._preferred_terrain()
            self._passed = leg.until
            self._terrain_frames = 0
            self.leg_index += 1
            self._fallback = [
                f
                for f in previous
                if f not in self._preferred_terrain() and f not in self.leg.avoid
            ]
            self._detector = self._new_detector()
            self._landmark_at = None
            self._lost_since = None
            detail = self.leg.readback(self.leg_index + 1)
            events.append(NavEvent(t, "leg_switch", detail, self.leg_index))
            return
        speed = max(float(self._state[3]), 0.0)
        braking = speed**2 / (2.0 * self.vehicle.params.max_brake * self._theta)
        if remaining <= braking + self.settings.stop_margin_m:
            self.status = "stopping"
            events.append(NavEvent(t, "stop", f"reached '{leg.until}'", self.leg_index))

    def _ahead(self, seen: Sighting | LandmarkEvent) -> float:
        """How far the car still has to drive to be level with a landmark sighted at ``seen``
        (its bottom edge's vehicle-frame ground point and distance).

        Level means the forward coordinate, not the range: a landmark 5 m ahead and 5 m to the
        side is 7 m away but is passed after 5 m (taking the range made every leg that ends at
        a roadside landmark switch 1-3 m late, at study 2's fork too late to see the sandy road).
        """
        forward = seen.ground[0] if math.isfinite(seen.ground[0]) else seen.distance_m
        return float(
            np.clip(forward - self._forward_offset(), 0.0, self.settings.landmark_ahead_max_m)
        )

    def _track_landmark(self, pooled: postprocess.PooledResult, index: int) -> None:
        """Refine where a sighted landmark stands from sightings near enough to trust.

        From a low camera the ground distance of a blob's bottom edge is coarse far away,
        good nearby, and now and then off in either direction; once sightings come within
        ``landmark_trusted_m`` the landmark stands at the median of the positions the last
        few of them imply. A blob cut off by the side of the frame is not used: as the car
        draws level with a roadside landmark its base leaves the view first, and the bottom of
        what is left (in study 2, seed 1023, the sculpture's body) put it 4-5 m too far. The
        score gate guards the first sighting only: near a landmark already sighted, a blob of
        its query is far likelier to be it, and the median handles a stray one (gating these
        too left one study-2 run with the far estimate alone).
        """
        s = self.settings
        sighting = find_blob(pooled.class_map, index, self.camera)
        if (
            sighting.counts(s.landmarks, pooled.class_map.size)
            and sighting.distance_m <= s.landmark_trusted_m
            and not sighting.at_side
        ):
            self._sightings.append(self._odometer + self._ahead(sighting))
            self._landmark_at = float(np.median(self._sightings[-s.landmark_sightings :]))

    def _forward_offset(self) -> float:
        """How far ahead of the rear axle the car's front is (m): distances end there."""
        return self.vehicle.params.length - 0.5 * (
            self.vehicle.params.length - self.vehicle.params.wheelbase
        )

    # ------------------------------------------------------------------ goal selection
    def _build_rays(self) -> list[tuple[float, np.ndarray, np.ndarray]]:
        """For each ray angle: distances along it and the flat grid indices of its cells.

        A ray starts where it first enters the camera's view and ends where it leaves it.
        """
        s = self.settings
        ny, nx = self.grid.shape
        x0, y0, res = s.grid_x_m[0], s.grid_y_m[0], s.grid_resolution_m
        rays = []
        half = np.radians(s.sector_half_angle_deg)
        for angle in np.linspace(-half, half, s.n_rays):
            dist = np.arange(0.2, s.grid_x_m[1], res / 2)
            xs, ys = dist * math.cos(angle), dist * math.sin(angle)
            col = np.floor((xs - x0) / res).astype(int)
            row = np.floor((ys - y0) / res).astype(int)
            ok = (col >= 0) & (col < nx) & (row >= 0) & (row < ny)
            ok &= self.grid.visible[np.clip(row, 0, ny - 1), np.clip(col, 0, nx - 1)]
            if not ok.any():
                rays.append((float(angle), dist[:0], row[:0]))
                continue
            first = int(np.argmax(ok))
            run = ok[first:]
            last = first + (int(np.argmin(run)) if not run.all() else len(run))
            rays.append((float(angle), dist[first:last], row[first:last] * nx + col[first:last]))
        return rays

    def _reaches(self, preferred: np.ndarray) -> np.ndarray:
        """How far each ray runs on preferred cells (kept clear by the car's half width).

        ``preferred``: bool (ny, nx), the cells where the wanted terrain wins.
        """
        s = self.settings
        good = preferred.astype(np.uint8)
        # close holes narrower than a lane marking's dash, then keep the car's half width clear
        good = cv2.morphologyEx(good, cv2.MORPH_CLOSE, self._hole_kernel)
        good = cv2.erode(good, self._clear_kernel).ravel().astype(bool)
        reaches = np.zeros(len(self._ray_cells))
        for i, (_, dist, cells) in enumerate(self._ray_cells):
            if len(cells) == 0:
                continue
            # the car's own hood hides the nearest cells: they count as preferred
            inside = good[cells] | (dist < s.near_field_m)
            head = inside[: max(1, len(inside) // 6)]
            if not head.any():
                continue
            start = int(np.argmax(head))
            run = inside[start:]
            end = start + (int(np.argmin(run)) if not run.all() else len(run))
            reaches[i] = dist[end - 1]
        return reaches

    def _choose_direction(self, preferred: np.ndarray) -> tuple[float, float]:
        """(angle rad, distance m) of the goal over the preferred cells.

        The rays that stay on the preferred terrain for the lookahead distance form fans; the
        goal is the middle of the fan nearest the previous direction, at the lookahead
        distance, so it sits near the middle of the terrain and the path does not cut
        corners. At a fork the near fan spans both branches; the branches separate farther
        out, so the branch is chosen there (the one nearest the previous direction: the car
        stays on the road it is on) and the near fan is cut at the gap between branches.
        """
        s = self.settings
        reaches = self._reaches(preferred)
        if reaches.max() < s.min_reach_m:
            return self._last_angle, float(reaches.max())
        speed = max(float(self._state[3]), 0.0) if self._state is not None else 0.0
        lookahead = float(
            np.clip(s.lookahead_m + s.lookahead_s * speed, s.min_reach_m, s.max_goal_m)
        )
        lookahead = min(lookahead, float(reaches.max()))
        angles = np.array([ray[0] for ray in self._ray_cells])
        low_limit, high_limit = 0, len(angles) - 1
        far_radius = 0.9 * min(s.max_goal_m, float(reaches.max()))
        branches = _runs(reaches >= far_radius)
        if len(branches) > 1 and far_radius > lookahead:
            centres = [angles[(a + b) // 2] for a, b in branches]
            k = int(np.argmin([abs(c - self._last_angle) for c in centres]))
            if k > 0:
                low_limit = (branches[k - 1][1] + branches[k][0]) // 2 + 1
            if k < len(branches) - 1:
                high_limit = (branches[k][1] + branches[k + 1][0]) // 2
        near = reaches >= lookahead - 1e-9
        near[:low_limit] = False
        near[high_limit + 1 :] = False
        best: tuple[float, int] | None = None
        for low, high in _runs(near):
            centre = (low + high) // 2
            far = float(np.minimum(reaches[low : high + 1], s.open_reach_m).max())
            score = far - s.turn_penalty_per_rad * abs(angles[centre] - self._last_angle)
            if best is None or score > best[0]:
                best = (score, centre)
        if best is None:
            return self._last_angle, float(reaches.max())
        return float(angles[best[1]]), lookahead

    def _speed_cap(
        self, angle: float, reach: float, uncertain_share: float, t: float, events: list[NavEvent]
    ) -> tuple[float, np.ndarray]:
        s = self.settings
        cap = self.leg.speed
        if reach < s.min_reach_m:
            if self._lost_since is None:
                self._lost_since = t
                events.append(
                    NavEvent(
                        t, "terrain_lost", f"'{self._terrain_words()}' not in view", self.leg_index
                    )
                )
            lost_for = t - self._lost_since
            if lost_for >= s.lost_stop_after_s:
                self.status = "failed: preferred terrain lost"
                self.finished = True
                events.append(
                    NavEvent(
                        t,
                        "failure",
                        f"'{self._terrain_words()}' not seen for {lost_for:.1f} s: safe stop",
                        self.leg_index,
                    )
                )
            elif lost_for >= s.lost_slow_after_s:
                cap *= s.lost_factor
            reach = max(reach, s.min_reach_m)
        elif self._lost_since is not None:
            self._lost_since = None
            events.append(
                NavEvent(
                    t, "terrain_found", f"'{self._terrain_words()}' back in view", self.leg_index
                )
            )
        self._last_angle = angle
        distance = float(np.clip(reach, s.min_reach_m, s.max_goal_m))
        curvature = 2.0 * abs(math.sin(angle)) / distance
        if curvature > 1e-6:
            cap = min(cap, math.sqrt(s.lateral_accel_mps2 / curvature))
        if uncertain_share > s.uncertain_share:
            cap *= s.uncertain_factor
        return float(cap), np.array([distance * math.cos(angle), distance * math.sin(angle)])

    def _terrain_words(self) -> str:
        return " or ".join(self.leg.terrain) or GENERIC_TERRAIN

    def _path_world(self, angle: float, goal_vehicle: np.ndarray) -> np.ndarray:
        """The circular arc from the car, tangent to its heading, through the goal (world frame)."""
        x, y, yaw = self._state[:3]
        distance = float(np.hypot(*goal_vehicle))
        curvature = 2.0 * math.sin(angle) / max(distance, 1e-6)
        length = distance * (angle / math.sin(angle) if abs(angle) > 1e-6 else 1.0)
        arc = np.linspace(0.15, 1.0, 10) * length
        if abs(curvature) > 1e-6:
            px, py = np.sin(curvature * arc) / curvature, (1 - np.cos(curvature * arc)) / curvature
        else:
            px, py = arc, np.zeros_like(arc)
        c, s = math.cos(yaw), math.sin(yaw)
        return np.column_stack([x + c * px - s * py, y + s * px + c * py])

    # ------------------------------------------------------------------ stopping
    def _brake(self) -> np.ndarray:
        params = self.vehicle.params
        speed = float(self._state[3]) if self._state is not None else 0.0
        accel = -min(params.max_brake, max(speed, 0.0) / self.settings.dt)
        return np.array([accel, 0.0])

    def _stop_step(
        self,
        t: float,
        queries: list[str],
        class_map: np.ndarray,
        events: list[NavEvent],
        timings: dict[str, float],
    ) -> NavStep:
        """Brake with the steering held; 'stopped' once standing still."""
        self._u = self._brake()
        if (
            self._state is not None
            and abs(self._state[3]) < self.settings.stop_speed_mps
            and self.status == "stopping"
        ):
            self.status = "stopped"
            self.finished = True
            events.append(NavEvent(t, "stopped", "standing still", self.leg_index))
        return NavStep(
            u=self._u.copy(), leg=self.leg_index, speed_cap=0.0, state=self._state.copy(),
            theta=self._theta, goal_world=None, class_map=class_map, queries=queries,
            status=self.status, events=events, timings_ms=timings,
        )  # fmt: skip

    def _fail(
        self,
        reason: str,
        t: float,
        queries: list[str],
        class_map: np.ndarray,
        events: list[NavEvent],
        timings: dict[str, float],
    ) -> NavStep:
        """End the run in a safe stop with ``reason``."""
        self.status = f"failed: {reason}"
        self.finished = True
        events.append(NavEvent(t, "failure", reason + ": safe stop", self.leg_index))
        return self._stop_step(t, queries, class_map, events, timings)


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


def _wins(cells: np.ndarray, indices: list[int]) -> np.ndarray:
    """Cells where the summed score of ``indices`` beats every other query's score."""
    others = [q for q in range(cells.shape[0]) if q not in indices]
    wanted = cells[indices].sum(axis=0)
    if not others:
        return np.ones(wanted.shape, dtype=bool)
    return wanted > cells[others].max(axis=0)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of True values."""
    runs = []
    start = None
    for i, value in enumerate(mask):
        if value and start is None:
            start = i
        elif not value and start is not None:
            runs.append((start, i - 1))
            start = None
    if start is not None:
        runs.append((start, len(mask) - 1))
    return runs


def _ms(start: float) -> float:
    return (time.perf_counter() - start) * 1e3
