"""``run.mcap`` of an in-process run: what the robot sensed and what the navigator did, per step.

Topics (the bus's names, so a run's bag and a robot's bag look alike): camera info, the camera
(CompressedImage: ``jpeg`` small, or ``png`` lossless so that ``replay`` sees the very pixels),
``/fix``, ``/imu``, ``/odom`` (each sample as sensed), ``/cmd_vel``, the estimate (Odometry),
the simulator's truth (``/sim/truth``, Odometry), status, overlay, grid, events and the plan.
The bag is written by its own thread into a hidden file beside the run folder and moved into
the folder when the run is written (``finish``), or removed (``discard``).
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import weakref
from pathlib import Path
from typing import Any

import numpy as np

from adverbnav.bus import convert
from adverbnav.bus.outputs import occupancy, overlay
from adverbnav.bus.pilot import command_twist
from adverbnav.bus.topics import Topics
from adverbnav.errors import ConfigError
from adverbnav.record.bag import BagWriter

__all__ = ["IMAGE_FORMATS", "RunBag", "record_step"]

IMAGE_FORMATS = ("jpeg", "png")


class RunBag:
    """Step observer of ``run_closed_loop`` that writes ``run.mcap``."""

    def __init__(self, directory: Path, sim: Any, plan: Any, images: str = "jpeg") -> None:
        if images not in IMAGE_FORMATS:
            raise ConfigError(f"--bag {images} is not one of {', '.join(IMAGE_FORMATS)}, none.")
        directory.mkdir(parents=True, exist_ok=True)
        self._scratch = Path(tempfile.mkdtemp(prefix=".run.", suffix=".partial", dir=directory))
        self.path = self._scratch / "run.mcap"
        # removes the scratch folder once finished or discarded, or at exit if neither came
        # (a second Ctrl-C between the drive and the run folder)
        self._remove_scratch = weakref.finalize(self, shutil.rmtree, self._scratch, True)
        self.images = images
        self.sim = sim
        self.topics = Topics()
        self.datum = convert.Datum()
        self.writer = BagWriter(self.path, background=True)
        self.writer.write(self.topics.camera_info, convert.camera_info(sim.camera.config, 0.0), 0.0)
        self.writer.write(self.topics.plan, convert.json_string(json.loads(plan.to_json())), 0.0)

    def observe(self, obs: Any, step: Any, nav: Any) -> None:
        """Record the observation ``step`` was computed from and what it decided."""
        w, topics, t = self.writer, self.topics, obs.t
        for stream, msg, stamp in convert.sensor_messages(
            obs.measurements, self.datum, self.sim.config.plant
        ):
            w.write(getattr(topics, stream), msg, stamp)
        image, fmt = obs.image, self.images
        w.write(topics.camera_compressed, lambda: convert.compressed_image(image, t, fmt=fmt), t)
        w.write(topics.cmd_vel, command_twist(step, nav.settings.dt, nav.vehicle.params), t)
        x, y, yaw, v = (float(a) for a in step.state[:4])
        estimate = convert.odometry(v, t, 0.0, pose=(x, y, yaw))
        estimate.header.frame_id = "world"
        w.write(topics.estimate, estimate, t)
        tx, ty, tyaw, tv = (float(a) for a in self.sim.truth.state[:4])
        truth = convert.odometry(tv, t, 0.0, pose=(tx, ty, tyaw))
        truth.header.frame_id = "world"
        w.write("/sim/truth", truth, t)
        status = {"t": round(t, 4), "leg": step.leg, "status": str(step.status),
                  "failure": step.failure, "speed_cap": round(step.speed_cap, 4)}  # fmt: skip
        w.write(topics.status, convert.json_string(status), t)
        class_map, queries = step.class_map, step.queries
        w.write(topics.overlay_compressed,
                lambda: convert.compressed_image(overlay(image, class_map, queries), t), t)  # fmt: skip
        g = nav.settings.goal
        cells = occupancy(nav.grid, step, len(nav.leg.terrain) or 1)
        w.write(
            topics.grid, convert.occupancy_grid(cells, g.resolution_m, (g.x_m[0], g.y_m[0]), t), t
        )
        for event in step.events:
            record = {
                "t": event.t,
                "kind": str(event.kind),
                "detail": event.detail,
                "leg": event.leg,
            }
            w.write(topics.events, convert.json_string(record), event.t)

    def finish(self, folder: Path) -> Path:
        """Close the bag and move it into ``folder`` as ``run.mcap``."""
        self.writer.close()
        target = folder / "run.mcap"
        os.replace(self.path, target)
        self._remove_scratch()
        return target

    def discard(self) -> None:
        """Close the bag and remove it (the run wrote no folder)."""
        self.writer.close()
        self._remove_scratch()


def record_step(
    bag: BagWriter,
    topics: Topics,
    out: Any,
    status: Any,
    overlay: Any,
    grid: Any,
    estimate: Any,
) -> None:
    """One ``drive`` step (a ``bus.pilot.PilotStep``) into its bag: the frame (lossless PNG,
    encoded by the bag's thread), the command, status, estimate, overlay (JPEG) and grid."""
    image, t = out.image, out.t
    bag.write(topics.camera_compressed, lambda: convert.compressed_image(image, t, fmt="png"), t)
    bag.write(topics.cmd_vel, out.twist, t)
    bag.write(topics.status, status, t)
    bag.write(topics.estimate, estimate, t)
    pixels = np.asarray(overlay.data).reshape(overlay.height, overlay.width, 3)
    bag.write(topics.overlay_compressed, lambda: convert.compressed_image(pixels, t), t)
    bag.write(topics.grid, grid, t)
