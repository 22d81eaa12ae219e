"""`adverbnav sim ...`: look at a scenario, export a labelled dataset."""

from __future__ import annotations

import argparse
import math
import os
import tempfile
from pathlib import Path

from adverbnav.errors import ConfigError, DatasetError

__all__ = ["register"]


def parse_size(text: str) -> tuple[int, int]:
    """'320x240' -> (320, 240)."""
    w, sep, h = text.lower().partition("x")
    if not sep or not w.isdigit() or not h.isdigit() or int(w) < 8 or int(h) < 8:
        raise ConfigError(f"--size '{text}' must look like WIDTHxHEIGHT, for example 320x240.")
    return int(w), int(h)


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
    world = World(scenario)
    out = Path(args.out or f"sim_view_{scenario.name.replace(':', '_')}")
    out.mkdir(parents=True, exist_ok=True)
    stem = scenario.name.replace(":", "_")
    top, _ = world.top_view(args.top_res)
    if args.pose:
        try:
            x, y, yaw_deg = (float(v) for v in args.pose.split(","))
        except ValueError:
            raise ConfigError(
                f"--pose '{args.pose}' must be X,Y,YAW_DEG in metres and degrees, e.g. 20,0,0."
            ) from None
        pose = (x, y, math.radians(yaw_deg))
    else:
        pose = world.start_pose
    cam_config = CameraConfig().resized(*parse_size(args.size))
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


def _dataset(args: argparse.Namespace) -> int:
    import time

    from adverbnav.sim.dataset import export_dataset

    if args.n < 1:
        raise ConfigError(f"--n {args.n} must be at least 1 frame.")
    t0 = time.perf_counter()
    out = export_dataset(args.out, args.n, args.seed, parse_size(args.size))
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
        "--seed", type=int, default=None, help="seed of a random world (with 'random')"
    )
    view.add_argument("--out", help="output folder (default: sim_view_NAME)")
    view.add_argument("--pose", help="camera pose X,Y,YAW_DEG (default: the scenario's start)")
    view.add_argument("--size", default="320x240", help="camera frame size WIDTHxHEIGHT")
    view.add_argument(
        "--world", choices=("raster", "mujoco"), default="raster",
        help="renderer: raster (default) or mujoco (3-D)",
    )  # fmt: skip
    view.add_argument(
        "--top-res", type=float, default=0.2, help="top view resolution (m per pixel)"
    )
    view.set_defaults(func=_view)

    ds = sub.add_parser("dataset", help="export labelled frames from random worlds")
    ds.add_argument("--n", type=int, required=True, help="number of frames")
    ds.add_argument(
        "--seed", type=int, default=0, help="seed (the same seed gives the same frames)"
    )
    ds.add_argument("--out", required=True, help="output folder (must not exist or be empty)")
    ds.add_argument("--size", default="320x240", help="frame size WIDTHxHEIGHT")
    ds.set_defaults(func=_dataset)
