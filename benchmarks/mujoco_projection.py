"""Pixel -> ground error on sloped MuJoCo worlds: flat projection vs the IMU's attitude.

    python benchmarks/mujoco_projection.py [--steps 150] [--json FILE]

The car drives short_road (10 Hz, speed cycling 0.5 -> 2.5 m/s with hard braking, steering
held on the road) in four versions of its world: flat, a uniform 8 deg slope at 30 deg to the
road, a road cut into a 20 deg hillside (level bed, 3 deg climb), and hills with bumps. For every frame, each ground pixel
whose true point (from the depth render) lies 1.5-10 m ahead is projected three ways:
``Camera.pixel_to_ground`` (the flat plane of the car's frame, what the navigator does now),
``AttitudeProjector`` with the noisy IMU attitude and a level ground plane, and the same
with the ground plane low-passed from the IMU (``under``). The table gives the median and
90th percentile of the horizontal error (m) and the median distance error (% of range).

A second table places the landmark sightings the same three ways: in every frame, the largest
blob of each object class in view (parked car, tree, bush; the segmentation render, at least
60 px, not cut by the frame's sides or bottom) is placed by ``perception.landmarks.find_blob``
with the navigator's camera (flat), and with ``AimedCamera`` on the IMU attitude over a level
or the low-passed ground plane (what the navigator now does); the truth is the median world
point (depth render) of the blob's bottom-row pixels that lie within 0.1 m of the terrain
(the object's base; blobs whose base is not seen are left out), 1.5-25 m ahead, in two range
bins: near enough to refine a landmark's place (10 m) and first sightings.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from reporting import write_json

from adverbnav.geometry.attitude import AimedCamera, AttitudeProjector, GroundPlane
from adverbnav.perception.landmarks import find_blob
from adverbnav.sim import SimConfig
from adverbnav.sim.classes import CLASSES, LANDMARKS, OBSTACLES
from adverbnav.sim.world import load_scenario

WORLDS = {
    "flat": {},
    "uniform slope 8 deg, 30 deg off the road": {"tilts": [{"heading_deg": 60, "grade_deg": 8}]},
    "road cut: level bed, hillside 20 deg": {
        "roads": [{"road": "main", "grade_deg": 3, "hillside": {"side": "left", "slope_deg": 20}}]
    },
    "hills + bumps": {
        "hills": [
            {"center": [14, 6], "radius_m": 5, "height_m": 1.2},
            {"center": [26, -5], "radius_m": 6, "height_m": -1.0},
            {"center": [36, 3], "radius_m": 4, "height_m": 0.8},
        ],
        "bumps": [{"along": {"road": "main", "s_m": 10}, "height_m": 0.06, "length_m": 1.0}],
    },
}


BINS = {"1.5-10 m": 10.0, "10-25 m": 25.0}
"""Range bins of the sightings: near enough to refine a landmark's place, and first sightings."""
BASE_M = 0.1
"""A blob's bottom-row pixel counts as the object's base when within this of the terrain (m)."""


def _frame(sim):
    """(segmentation render, true heading-frame forward and left of every pixel's world point,
    its height above the terrain)."""
    from adverbnav.sim.mujoco.labels import ground_points

    d = sim.data
    cid = sim.scene.ids["camera"]
    depth = sim._render("depth")
    seg = sim._render("seg")
    pts = ground_points(depth, d.cam_xpos[cid], d.cam_xmat[cid], sim.fovy_deg)
    x, y, yaw = sim.truth.state[:3]
    c, s = math.cos(yaw), math.sin(yaw)
    rel = pts[..., :2] - (x, y)
    above = pts[..., 2] - sim.scene.ground.height_at(pts[..., 0], pts[..., 1])
    return seg, rel[..., 0] * c + rel[..., 1] * s, -rel[..., 0] * s + rel[..., 1] * c, above


def _sightings(sim, seg, fwd, left, above, plane, imu, heading) -> dict[str, np.ndarray]:
    """Horizontal and range error of each object class's sighting, per range bin and projection
    (only blobs whose bottom row shows the object where it meets the ground)."""
    cls = np.where(seg[..., 1] == 5, sim.scene.geom_class[np.maximum(seg[..., 0], 0)], 0)
    objects = [int(c) for c in np.unique(cls) if CLASSES.get(int(c)) in (*LANDMARKS, *OBSTACLES)]
    cams = {
        "flat (car plane)": sim.camera,
        "IMU, level ground": AimedCamera(sim.camera, imu.roll, imu.pitch),
        "IMU, ground low-passed": AimedCamera(
            sim.camera, imu.roll, imu.pitch, plane.normal(heading)
        ),
    }
    out: dict[str, list] = {f"{b}: {name}": [] for b in BINS for name in cams}
    h, w = cls.shape
    for c in objects:
        first = find_blob(cls, c)
        bottom = int(first.bottom[1] - 0.5)
        if first.pixels < 60 or first.at_side or bottom >= h - 1:
            continue
        on = np.flatnonzero((cls[bottom] == c) & (above[bottom] < BASE_M))
        if not len(on):
            continue  # the base is hidden (or the blob's bottom is a body above the ground)
        truth = np.array([np.median(fwd[bottom, on]), np.median(left[bottom, on])])
        r = float(np.hypot(*truth))
        if not (truth[0] > 1.5 and r < 25.0):
            continue
        near = next(b for b, top in BINS.items() if r <= top)
        for name, cam in cams.items():
            e = np.array(find_blob(cls, c, cam).ground)
            err = float(np.hypot(*(e - truth))) if np.all(np.isfinite(e)) else 25.0
            rel = abs(float(np.hypot(*e)) - r) / r if np.all(np.isfinite(e)) else 1.0
            out[f"{near}: {name}"].append((err, rel))
    return {k: np.array(v).reshape(-1, 2) for k, v in out.items()}


def _errors(sim, proj, plane, imu, heading, rng_px, frame) -> dict[str, np.ndarray]:
    seg, fwd, left, _ = frame
    ground = (seg[..., 1] == 5) & (sim.scene.geom_class[np.maximum(seg[..., 0], 0)] == 255)
    rng = np.hypot(fwd, left)
    sel = ground & (fwd > 1.5) & (rng < 10.0)
    vv, uu = np.nonzero(sel)
    if len(uu) > 4000:
        pick = rng_px.choice(len(uu), 4000, replace=False)
        uu, vv = uu[pick], vv[pick]
    truth = np.column_stack([fwd[vv, uu], left[vv, uu]])
    est = {
        "flat (car plane)": sim.camera.pixel_to_ground(uu, vv),
        "IMU, level ground": proj.pixel_to_ground(uu, vv, imu.roll, imu.pitch),
        "IMU, ground low-passed": proj.pixel_to_ground(
            uu, vv, imu.roll, imu.pitch, plane.normal(heading)
        ),
    }
    r = np.hypot(*truth.T)
    out = {}
    for name, e in est.items():
        err = np.hypot(*(e - truth).T)
        rel_err = np.abs(np.hypot(*e.T) - r) / r
        out[name] = np.column_stack([np.nan_to_num(err, nan=10.0), np.nan_to_num(rel_err, nan=1.0)])
    return out


def run(world: str, elevation: dict, steps: int) -> dict:
    from adverbnav.sim.mujoco import MujocoSim

    sc = load_scenario("short_road")
    if elevation:
        sc = sc.model_validate({**sc.model_dump(), "elevation": elevation})
    sim = MujocoSim(sc, seed=0, config=SimConfig(render_images=False))
    proj = AttitudeProjector(sim.camera)
    plane = GroundPlane("under")
    obs = sim.reset()
    rng_px = np.random.default_rng(0)
    acc: dict[str, list[np.ndarray]] = {}
    target = 2.5
    for k in range(steps):
        v = float(sim.truth.state[3])
        if v > 2.4:
            target = 0.5
        elif v < 0.6:
            target = 2.5
        a = float(np.clip(3.0 * (target - v), -4.0, 2.5))
        st = sim.truth.state
        steer = float(np.clip(-1.5 * st[1] - 2.0 * st[2], -1.0, 1.0))
        obs, _ = sim.step([a, steer], 0.1)
        heading = next(m.yaw for m in reversed(obs.measurements) if m.yaw is not None)
        for sample in obs.imu:
            plane.update(sample.t, sample.roll, sample.pitch, heading)
        if sim.done:
            break
        if k >= 10 and obs.imu:
            frame = _frame(sim)
            imu = obs.imu[-1]
            for name, e in _errors(sim, proj, plane, imu, heading, rng_px, frame).items():
                acc.setdefault(name, []).append(e)
            for name, e in _sightings(sim, *frame, plane, imu, heading).items():
                acc.setdefault(f"landmark {name}", []).append(e)
    res = {}
    for name, parts in acc.items():
        e = np.vstack(parts)
        if not len(e):
            continue
        res[name] = {
            "median_m": float(np.median(e[:, 0])),
            "p90_m": float(np.percentile(e[:, 0], 90)),
            "median_range_pct": float(100 * np.median(e[:, 1])),
            "frames": len(parts) if not name.startswith("landmark") else len(e),
        }
    sim.close()
    return res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    report = {}
    for world, elev in WORLDS.items():
        report[world] = run(world, elev, args.steps)
    for what, count in (("ground pixels", "frames"), ("landmark sightings", "blobs")):
        print(f"\n{what}\n{'world':42} {'projection':34} {'median m':>9} {'p90 m':>7} "
              f"{'range %':>8} {count:>7}")  # fmt: skip
        for world, rows in report.items():
            for name, r in rows.items():
                if name.startswith("landmark ") != (what == "landmark sightings"):
                    continue
                print(f"{world:42} {name.removeprefix('landmark '):34} {r['median_m']:9.3f} "
                      f"{r['p90_m']:7.3f} {r['median_range_pct']:8.1f} {r['frames']:7d}")  # fmt: skip
    write_json(args.json, report)


if __name__ == "__main__":
    main()
