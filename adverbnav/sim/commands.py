"""`adverbnav sim ...`: look at a scenario, export a labelled dataset."""

from __future__ import annotations

import argparse
import math
import os
import tempfile
from pathlib import Path

from adverbnav.errors import ConfigError, DatasetError
from adverbnav.inputs import bounded_float, bounded_int, check_output_folder, parse_frame_size, seed

__all__ = ["register"]


def parse_size(text: str) -> tuple[int, int]:
    """'320x240' -> (320, 240), each side 8 to 4096 pixels."""
    return parse_frame_size(text)


MAX_TOP_PIXELS = 64_000_000
"""Largest top view (pixels, about 250 MB with its labels): caps ``--top-res`` on big worlds."""
MAX_FRAMES = 1_000_000
"""Most frames one ``sim dataset`` writes."""


def _write_png(path: Path, rgb) -> None:
    import cv2

    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".png", dir=path.parent)
    os.close(fd)
    try:
        if not cv2.imwrite(tmp, cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
            raise DatasetError(f"Could not write '{path}'; check that the folder is writable.")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _view(args: argparse.Namespace) -> int:
    import numpy as np

    from adverbnav.geometry.camera import Camera, CameraConfig
    from adverbnav.sim.classes import colorize
    from adverbnav.sim.render import Lighting, Renderer
    from adverbnav.sim.world import World, load_scenario

    name = (
        args.scenario
        if args.seed is None
        else f"random:{args.seed}"
        if args.scenario == "random"
        else args.scenario
    )
    scenario = load_scenario(name)
    size = parse_size(args.size)
    x0, y0, x1, y1 = scenario.bounds
    pixels = math.ceil((x1 - x0) / args.top_res) * math.ceil((y1 - y0) / args.top_res)
    if pixels > MAX_TOP_PIXELS:
        finest = math.sqrt((x1 - x0) * (y1 - y0) / MAX_TOP_PIXELS)
        raise ConfigError(
            f"--top-res {args.top_res:g} would make a top view of {pixels:,} pixels (at most "
            f"{MAX_TOP_PIXELS:,}); use at least {math.ceil(finest * 1000) / 1000:g} m per pixel."
        )
    pose = _parse_pose(args.pose, scenario.bounds) if args.pose else None
    out = check_output_folder(args.out or f"sim_view_{scenario.name.replace(':', '_')}", "--out")
    world = World(scenario)
    pose = pose or world.start_pose
    out.mkdir(parents=True, exist_ok=True)
    stem = scenario.name.replace(":", "_")
    top, _ = world.top_view(args.top_res)
    cam_config = CameraConfig().resized(*size)
    if args.world == "mujoco":
        from adverbnav.sim.env import SimConfig
        from adverbnav.sim.mujoco import MujocoSim

        sim = MujocoSim(scenario, config=SimConfig(camera=cam_config))
        image, labels = sim.view(*pose)
        sim.close()
        stem += "_mujoco"
    else:
        frame = Renderer(world, Camera(cam_config)).render(
            *pose, Lighting(), rng=np.random.default_rng(0)
        )
        image, labels = frame.image, frame.labels
    paths = [out / f"{stem}_top.png", out / f"{stem}_camera.png", out / f"{stem}_labels.png"]
    for p, img in zip(paths, (top, image, colorize(labels)), strict=True):
        _write_png(p, img)
    for p in paths:
        print(p)
    return 0


def _parse_pose(text: str, bounds: tuple[float, float, float, float]) -> tuple[float, float, float]:
    """'X,Y,YAW_DEG' -> (x, y, yaw in rad); the point must lie inside the world."""
    try:
        x, y, yaw_deg = (float(v) for v in text.split(","))
    except ValueError:
        raise ConfigError(
            f"--pose '{text}' must be X,Y,YAW_DEG in metres and degrees, e.g. 20,0,0."
        ) from None
    if not all(math.isfinite(v) for v in (x, y, yaw_deg)):
        raise ConfigError(f"--pose '{text}' must hold finite numbers, e.g. 20,0,0.")
    if not (bounds[0] <= x <= bounds[2] and bounds[1] <= y <= bounds[3]):
        raise ConfigError(
            f"--pose '{text}' lies outside the world [{bounds[0]:g}, {bounds[2]:g}] x "
            f"[{bounds[1]:g}, {bounds[3]:g}] m; give a point inside it."
        )
    return x, y, math.radians(yaw_deg % 360.0)


def _dataset(args: argparse.Namespace) -> int:
    import time

    from adverbnav.sim.dataset import export_dataset

    size = parse_size(args.size)
    check_output_folder(args.out, "--out")
    t0 = time.perf_counter()
    out = export_dataset(args.out, args.n, args.seed, size)
    dt = time.perf_counter() - t0
    print(f"wrote {args.n} frames in {dt:.1f} s ({1000 * dt / args.n:.1f} ms per frame)")
    print(out)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``adverbnav sim view`` and ``adverbnav sim dataset``."""
    sim = subparsers.add_parser("sim", help="the simulator: view scenarios, export datasets")
    sub = sim.add_subparsers(dest="sim_command", metavar="SIM_COMMAND")
    sub.required = True

    view = sub.add_parser("view", help="write a top view and a camera frame of a scenario")
    view.add_argument(
        "scenario",
        help="shipped name (paper_study1, paper_study2, short_road), 'random', or a YAML path",
    )
    view.add_argument(
        "--seed", type=seed, default=None, help="seed of a random world (with 'random')"
    )
    view.add_argument("--out", help="output folder (default: sim_view_NAME)")
    view.add_argument("--pose", help="camera pose X,Y,YAW_DEG (default: the scenario's start)")
    view.add_argument(
        "--size", default="320x240", help="camera frame size WIDTHxHEIGHT (8 to 4096 a side)"
    )
    view.add_argument(
        "--world", choices=("raster", "mujoco"), default="raster",
        help="renderer: raster (default) or mujoco (3-D)",
    )  # fmt: skip
    view.add_argument(
        "--top-res",
        type=bounded_float(0.01, 100.0),
        default=0.2,
        help="top view resolution (m per pixel, 0.01 to 100; the view is capped at 64 Mpixel)",
    )
    view.set_defaults(func=_view)

    ds = sub.add_parser("dataset", help="export labelled frames from random worlds")
    ds.add_argument(
        "--n", type=bounded_int(1, MAX_FRAMES), required=True, help="number of frames (1 to 1e6)"
    )
    ds.add_argument(
        "--seed", type=seed, default=0, help="seed (the same seed gives the same frames)"
    )
    ds.add_argument("--out", required=True, help="output folder (must not exist or be empty)")
    ds.add_argument("--size", default="320x240", help="frame size WIDTHxHEIGHT (8 to 4096 a side)")
    ds.set_defaults(func=_dataset)
