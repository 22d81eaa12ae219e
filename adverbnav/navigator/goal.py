"""Where to drive on a bird's-eye grid: ray fans, the fork choice and the arc path.

Pure functions of their inputs (no navigator state): a :class:`RayFan` is built once from the
grid's visible cells; ``reaches`` measures how far each ray runs on preferred cells,
``choose_direction`` turns those reaches into a goal direction and distance, and
``arc_path`` draws the circular arc from the car through the goal.

Grid convention (as ``geometry.camera.BirdsEyeGrid``): rows run along y (left positive) from
``y_m[0]``, columns along x (forward) from ``x_m[0]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

__all__ = [
    "GoalSettings",
    "RayFan",
    "arc_path",
    "choose_direction",
    "fork_branches",
    "runs",
    "wins",
]


@dataclass(frozen=True)
class GoalSettings:
    """How the goal is chosen on the grid."""

    x_m: tuple[float, float] = (0.0, 10.0)
    """Forward extent of the bird's-eye grid (m, vehicle frame)."""
    y_m: tuple[float, float] = (-6.0, 6.0)
    """Lateral extent of the bird's-eye grid (m, left positive)."""
    resolution_m: float = 0.1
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


class RayFan:
    """The rays of the forward sector over a grid, and the kernels that clean preferred cells.

    ``visible``: bool (ny, nx), the cells the camera sees; a ray starts where it first enters
    the view and ends where it leaves it.
    """

    def __init__(self, visible: np.ndarray, settings: GoalSettings) -> None:
        s = self.settings = settings
        ny, nx = self.shape = visible.shape
        x0, y0, res = s.x_m[0], s.y_m[0], s.resolution_m
        half = np.radians(s.sector_half_angle_deg)
        self.angles = np.linspace(-half, half, s.n_rays)
        """Ray angles (rad, left positive)."""
        self.distances: list[np.ndarray] = []
        """Per ray: distances of its samples from the rear axle (m)."""
        self.cells: list[np.ndarray] = []
        """Per ray: flat grid indices of its samples."""
        for angle in self.angles:
            dist = np.arange(0.2, s.x_m[1], res / 2)
            xs, ys = dist * math.cos(angle), dist * math.sin(angle)
            col = np.floor((xs - x0) / res).astype(int)
            row = np.floor((ys - y0) / res).astype(int)
            ok = (col >= 0) & (col < nx) & (row >= 0) & (row < ny)
            ok &= visible[np.clip(row, 0, ny - 1), np.clip(col, 0, nx - 1)]
            if not ok.any():
                self.distances.append(dist[:0])
                self.cells.append(row[:0])
                continue
            first = int(np.argmax(ok))
            run = ok[first:]
            last = first + (int(np.argmin(run)) if not run.all() else len(run))
            self.distances.append(dist[first:last])
            self.cells.append(row[first:last] * nx + col[first:last])
        self._pack()
        hole = max(1, int(round(s.hole_m / res)))
        radius = max(1, int(round(s.clearance_m / res)))
        self._hole = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * hole + 1, 2 * hole + 1))
        self._clear = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius + 1, 2 * radius + 1))

    def _pack(self) -> None:
        """The rays as one padded table (a ray per row, at least one False past its end), so
        ``reaches`` looks at all of them in a few array operations."""
        lengths = np.array([len(c) for c in self.cells], dtype=int)
        width = int(lengths.max(initial=0)) + 1
        column = np.arange(width)
        self._valid = column < lengths[:, None]
        self._cells = np.zeros((len(self.cells), width), dtype=np.intp)
        self._dist = np.zeros((len(self.cells), width))
        for i, (dist, cells) in enumerate(zip(self.distances, self.cells, strict=True)):
            self._cells[i, : len(cells)] = cells
            self._dist[i, : len(dist)] = dist
        self._near = self._valid & (self._dist < self.settings.near_field_m)
        self._head = column < np.maximum(1, lengths // 6)[:, None]
        self._column = column

    def reaches(self, preferred: np.ndarray) -> np.ndarray:
        """How far each ray runs on preferred cells (kept clear by the car's half width).

        ``preferred``: bool (ny, nx), the cells where the wanted terrain wins. Holes narrower
        than a lane marking's dash are closed first; the cells under the car's hood count as
        preferred; a ray counts only from a preferred cell in its first sixth, and runs to
        the last cell before its first non-preferred one after that.
        """
        good = preferred.astype(np.uint8)
        good = cv2.morphologyEx(good, cv2.MORPH_CLOSE, self._hole)
        good = cv2.erode(good, self._clear).ravel().astype(bool)
        inside = (good[self._cells] & self._valid) | self._near
        head = inside & self._head
        start = np.argmax(head, axis=1)
        stop = ~inside & (self._column >= start[:, None])
        end = np.argmax(stop, axis=1)  # the padding column is never inside: always found
        rows = np.arange(len(end))
        return np.where(head.any(axis=1), self._dist[rows, np.maximum(end - 1, 0)], 0.0)


def _lookahead(reaches: np.ndarray, speed: float, s: GoalSettings) -> float:
    lookahead = float(np.clip(s.lookahead_m + s.lookahead_s * speed, s.min_reach_m, s.max_goal_m))
    return min(lookahead, float(reaches.max()))


def fork_branches(
    reaches: np.ndarray, speed: float, settings: GoalSettings
) -> list[tuple[int, int]]:
    """The ray runs of the branches where the preferred terrain forks ahead; [] for no fork.

    The branches are told apart farther out than the lookahead: the rays that reach
    ``0.9 * min(max_goal_m, longest reach)`` form more than one run there.
    """
    s = settings
    longest = float(reaches.max())
    if longest < s.min_reach_m:
        return []
    far_radius = 0.9 * min(s.max_goal_m, longest)
    branches = runs(reaches >= far_radius)
    if len(branches) > 1 and far_radius > _lookahead(reaches, speed, s):
        return branches
    return []


def choose_direction(
    reaches: np.ndarray,
    angles: np.ndarray,
    last_angle: float,
    speed: float,
    settings: GoalSettings,
    turn: str | None = None,
) -> tuple[float, float]:
    """(angle rad, distance m) of the goal given each ray's reach.

    The rays that stay on the preferred terrain for the lookahead distance form fans; the
    goal is the middle of the fan nearest the previous direction ``last_angle``, at the
    lookahead distance, so it sits near the middle of the terrain and the path does not cut
    corners. At a fork the near fan spans both branches; the branches separate farther out,
    so the branch is chosen there (the one nearest the previous direction: the car stays on
    the road it is on) and the near fan is cut at the gap between branches. A said ``turn``
    ('left' / 'right') picks the leftmost / rightmost branch instead. With no ray reaching
    ``min_reach_m`` the previous direction is kept with the longest reach.
    """
    s = settings
    longest = float(reaches.max())
    if longest < s.min_reach_m:
        return last_angle, longest
    lookahead = _lookahead(reaches, speed, s)
    low_limit, high_limit = 0, len(angles) - 1
    branches = fork_branches(reaches, speed, s)
    if branches:
        centres = [angles[(a + b) // 2] for a, b in branches]
        k = int(np.argmin([abs(c - last_angle) for c in centres]))
        if turn in ("left", "right"):  # angles grow to the left
            k = int(np.argmax(centres) if turn == "left" else np.argmin(centres))
        if k > 0:
            low_limit = (branches[k - 1][1] + branches[k][0]) // 2 + 1
        if k < len(branches) - 1:
            high_limit = (branches[k][1] + branches[k + 1][0]) // 2
    near = reaches >= lookahead - 1e-9
    near[:low_limit] = False
    near[high_limit + 1 :] = False
    best: tuple[float, int] | None = None
    for low, high in runs(near):
        centre = (low + high) // 2
        far = float(np.minimum(reaches[low : high + 1], s.open_reach_m).max())
        score = far - s.turn_penalty_per_rad * abs(angles[centre] - last_angle)
        if best is None or score > best[0]:
            best = (score, centre)
    if best is None:
        return last_angle, longest
    return float(angles[best[1]]), lookahead


def arc_path(state: np.ndarray, angle: float, goal_vehicle: np.ndarray) -> np.ndarray:
    """Ten points (world frame) of the circular arc from the car, tangent to its heading,
    through ``goal_vehicle`` (vehicle frame), which lies at ``angle``."""
    x, y, yaw = state[:3]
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


def wins(cells: np.ndarray, indices: list[int]) -> np.ndarray:
    """Cells where the summed score of ``indices`` beats every other query's score."""
    others = [q for q in range(cells.shape[0]) if q not in indices]
    wanted = cells[indices].sum(axis=0)
    if not others:
        return np.ones(wanted.shape, dtype=bool)
    return wanted > cells[others].max(axis=0)


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of True values."""
    out = []
    start = None
    for i, value in enumerate(mask):
        if value and start is None:
            start = i
        elif not value and start is not None:
            out.append((start, i - 1))
            start = None
    if start is not None:
        out.append((start, len(mask) - 1))
    return out
