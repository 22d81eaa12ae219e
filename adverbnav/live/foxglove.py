"""``--foxglove [PORT]``: a live Foxglove view of a drive (websocket server on 127.0.0.1).

Channels (Foxglove schemas, or JSON):

    /camera           CompressedImage (JPEG)   the camera frame
    /overlay          CompressedImage (JPEG)   the frame beside its segmentation
    /grid             Grid (int8 'occupancy')  bird's-eye grid in base_link: 0 preferred, 100 not, -1 unseen
    /pose             PoseInFrame              estimated pose in 'world'
    /cmd              JSON                     speed and yaw rate commanded, accel and steering rate
    /speed            JSON                     estimated speed, the leg's cap, leg, status
    /plan             JSON                     the plan
    /events           JSON                     landmarks, leg switches, stops, failures

Open Foxglove, "Open connection", ``ws://127.0.0.1:PORT``. Clients must ask for the websocket
subprotocol ``foxglove.sdk.v1``. The server binds to the loopback only.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from adverbnav.errors import ConfigError

__all__ = ["LiveView"]

_OBJECT = {"type": "object"}


class LiveView:
    """A Foxglove websocket server fed one navigator step at a time; ``close()`` stops it."""

    def __init__(self, port: int = 8765, name: str = "adverbnav") -> None:
        import foxglove
        from foxglove.channels import CompressedImageChannel, GridChannel, PoseInFrameChannel

        if not 0 <= port <= 65535:
            raise ConfigError(f"--foxglove port {port} is not a port; give 1024..65535 (or 0).")
        self._context = foxglove.Context()
        try:
            self._server = foxglove.start_server(
                name=name, host="127.0.0.1", port=port, context=self._context
            )
        except Exception as error:  # the port is taken or not allowed
            raise ConfigError(
                f"Cannot serve Foxglove on 127.0.0.1:{port} ({error}); pick a free port."
            ) from None
        ctx = self._context
        self._camera = CompressedImageChannel("/camera", context=ctx)
        self._overlay = CompressedImageChannel("/overlay", context=ctx)
        self._grid = GridChannel("/grid", context=ctx)
        self._pose = PoseInFrameChannel("/pose", context=ctx)
        self._json = {
            name: foxglove.Channel(f"/{name}", schema=_OBJECT, message_encoding="json", context=ctx)
            for name in ("cmd", "speed", "plan", "events")
        }
        self.published = 0

    @property
    def port(self) -> int:
        return self._server.port

    # -- feeding
    def frame(self, t: float, image: np.ndarray, overlay: np.ndarray | None = None) -> None:
        """The camera frame (and its overlay) at ``t`` seconds."""
        self._camera.log(_jpeg(image, t, "camera"), log_time=_ns(t))
        if overlay is not None:
            self._overlay.log(_jpeg(overlay, t, "camera"), log_time=_ns(t))
        self.published += 1

    def navigator(self, t: float, step: Any, command: dict[str, float]) -> None:
        """Pose, speed and cap, command of one navigator step."""
        from foxglove.messages import Pose, PoseInFrame, Quaternion, Vector3

        x, y, yaw, v = (float(a) for a in step.state[:4])
        pose = Pose(
            position=Vector3(x=x, y=y, z=0.0),
            orientation=Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)),
        )
        self._pose.log(
            PoseInFrame(timestamp=_stamp(t), frame_id="world", pose=pose), log_time=_ns(t)
        )
        self._json["speed"].log(
            {
                "t": t,
                "speed": v,
                "cap": float(step.speed_cap),
                "leg": int(step.leg),
                "status": step.status,
            },  # fmt: skip
            log_time=_ns(t),
        )
        self._json["cmd"].log(
            {"t": t, **command, "accel": float(step.u[0]), "steer_rate": float(step.u[1])},
            log_time=_ns(t),
        )

    def grid(self, t: float, occupancy: np.ndarray, resolution: float, origin: tuple) -> None:
        """The bird's-eye grid (int8 rows along y, columns along x) in ``base_link``."""
        from foxglove.messages import (
            Grid,
            PackedElementField,
            PackedElementFieldNumericType,
            Pose,
            Quaternion,
            Vector2,
            Vector3,
        )

        ny, nx = occupancy.shape
        grid = Grid(
            timestamp=_stamp(t), frame_id="base_link", column_count=nx,
            cell_size=Vector2(x=resolution, y=resolution),
            pose=Pose(position=Vector3(x=origin[0], y=origin[1], z=0.0),
                      orientation=Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)),
            row_stride=nx, cell_stride=1,
            fields=[PackedElementField(name="occupancy", offset=0,
                                       type=PackedElementFieldNumericType.Int8)],
            data=np.ascontiguousarray(occupancy, np.int8).tobytes(),
        )  # fmt: skip
        self._grid.log(grid, log_time=_ns(t))

    def plan(self, plan: Any) -> None:
        self._json["plan"].log(json.loads(plan.to_json()))

    def event(self, record: dict[str, Any]) -> None:
        self._json["events"].log(json.loads(json.dumps(record, default=str)))

    def step(self, out: Any, status: dict[str, Any], pilot: Any) -> None:
        """Everything of one ``drive`` step (a ``PilotStep``)."""
        self._show(out.t, out.image, out.step, pilot.navigator, out.twist)

    def observe(self, obs: Any, step: Any, nav: Any) -> None:
        """Everything of one in-process step (a step observer of ``run_closed_loop``)."""
        from adverbnav.bus.pilot import command_twist

        twist = command_twist(step, nav.settings.dt, nav.vehicle.params)
        self._show(obs.t, obs.image, step, nav, twist)

    def _show(self, t: float, image: np.ndarray, step: Any, nav: Any, twist: Any) -> None:
        from adverbnav.bus.outputs import occupancy, overlay

        self.frame(t, image, overlay(image, step.class_map, step.queries))
        self.navigator(
            t, step, {"speed": float(twist.linear.x), "yaw_rate": float(twist.angular.z)}
        )
        g = nav.settings.goal
        cells = occupancy(nav.grid, step, len(nav.leg.terrain) or 1)
        self.grid(t, cells, g.resolution_m, (g.x_m[0], g.y_m[0]))
        for event in step.events:
            self.event({"t": event.t, "kind": str(event.kind), "detail": event.detail})

    def close(self) -> None:
        """Stop the server (idempotent)."""
        if self._server is not None:
            self._server.stop()
            self._server = None


def _ns(t: float) -> int:
    return int(round(t * 1e9))


def _stamp(t: float) -> Any:
    from foxglove.messages import Timestamp

    ns = _ns(t)
    return Timestamp(sec=ns // 1_000_000_000, nsec=ns % 1_000_000_000)


def _jpeg(rgb: np.ndarray, t: float, frame_id: str) -> Any:
    import cv2
    from foxglove.messages import CompressedImage

    ok, data = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR),
                            [cv2.IMWRITE_JPEG_QUALITY, 80])  # fmt: skip
    return CompressedImage(
        timestamp=_stamp(t), frame_id=frame_id, data=data.tobytes(), format="jpeg"
    )
