"""The MPC's per-stage reference: points along the path spaced by a feasible speed profile."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["NREF", "stage_references"]

NREF = 7
"""Per-stage reference: x, y, tangent (2), speed, along-track weight, heading weight."""


def stage_references(
    x0: np.ndarray,
    path: np.ndarray,
    cap: float,
    n: int,
    dt: float,
    accel: float,
    decel: float,
    turn_speed: float,
) -> np.ndarray:
    """Per-stage reference (x, y, tx, ty, v, -, -): points along the path spaced by a speed
    profile that ramps from the current speed toward the cap and stops at the path's end."""
    seg = np.diff(path, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    keep = length > 1e-9
    refs = np.zeros((n + 1, NREF))
    if not np.any(keep):
        refs[:, 0:2] = path[-1]
        refs[:, 2] = math.cos(x0[2])
        refs[:, 3] = math.sin(x0[2])
        return refs
    starts = path[:-1][keep]
    seg = seg[keep]
    length = length[keep]
    cum = np.concatenate([[0.0], np.cumsum(length)])
    rel = x0[:2] - starts
    t = np.clip((rel * seg).sum(axis=1) / length**2, 0.0, 1.0)
    dist = np.hypot(*(rel - t[:, None] * seg).T)
    i = int(np.argmin(dist))
    s_now = cum[i] + t[i] * length[i]
    total = cum[-1]
    # turning toward a direction far from the heading is done slowly: the reference speed
    # scales with (1 + cos(heading error)) / 2, never below turn_speed
    align = (math.cos(x0[2]) * seg[i, 0] + math.sin(x0[2]) * seg[i, 1]) / length[i]
    cap = max(min(cap, turn_speed), cap * 0.5 * (1.0 + align))
    # speed profile: ramp from the current speed toward the cap, then brake to stop at the end
    # of the path; two fixed-point passes couple the stop limit to the arc lengths it implies
    ramp = np.minimum(cap, max(float(x0[3]), 0.0) + accel * dt * np.arange(n + 1))
    ramp[0] = min(cap, max(float(x0[3]), 0.0))
    speeds = ramp
    for _ in range(2):
        arcs = s_now + dt * np.concatenate([[0.0], np.cumsum(speeds[:-1])])
        speeds = np.minimum(ramp, np.sqrt(2.0 * decel * np.maximum(total - arcs, 0.0)))
    arcs = np.minimum(s_now + dt * np.concatenate([[0.0], np.cumsum(speeds[:-1])]), total)
    idx = np.clip(np.searchsorted(cum, arcs, side="right") - 1, 0, len(length) - 1)
    frac = (arcs - cum[idx]) / length[idx]
    refs[:, 0:2] = starts[idx] + frac[:, None] * seg[idx]
    refs[:, 2] = seg[idx, 0] / length[idx]
    refs[:, 3] = seg[idx, 1] / length[idx]
    refs[:, 4] = speeds
    return refs
