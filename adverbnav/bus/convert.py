"""Conversion between adverbnav's values and ROS 2 messages (rosbags message objects).

Conventions (REP 103/105): x east, y north, yaw counter-clockwise from east; the vehicle frame
``base_link`` has x forward, y left. GNSS fixes become local east/north metres around a datum
(an equirectangular projection: exact to millimetres over a few kilometres).

Commands: the navigator decides (acceleration, steering rate) for the next period ``dt``; on
``cmd_vel`` that is the speed and yaw rate it leads to (``Twist``: linear.x = v + a dt,
angular.z = v tan(steer) / wheelbase with the steering reached after ``dt``), and on
``AckermannDriveStamped`` speed and steering angle, with the acceleration and steering rate
themselves. ``action_from_twist`` is the low-level inverse a robot's speed and steering loops
perform; the simulator uses it to obey ``cmd_vel``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from adverbnav.bus.types import message, ros_time, stamp_seconds
from adverbnav.control.vehicle import VehicleParams
from adverbnav.errors import ConfigError
from adverbnav.geometry.camera import CameraConfig
from adverbnav.messages import Measurement

__all__ = [
    "Datum",
    "action_from_ackermann",
    "action_from_twist",
    "ackermann_from_command",
    "ackermann_stop",
    "camera_config_from_info",
    "camera_info",
    "compressed_image",
    "header",
    "image_from_msg",
    "image_msg",
    "imu",
    "json_string",
    "measurement_from_msg",
    "navsat",
    "occupancy_grid",
    "odometry",
    "twist_from_command",
    "yaw_from_quaternion",
]

EARTH_RADIUS_M = 6_378_137.0


@dataclass(frozen=True)
class Datum:
    """The GNSS point that is (0, 0) of the local east/north frame."""

    latitude: float = 45.5048
    """Degrees north."""
    longitude: float = -73.5772
    """Degrees east."""

    def to_fix(self, x: float, y: float) -> tuple[float, float]:
        """(latitude, longitude) of local (east, north) metres."""
        lat = self.latitude + math.degrees(y / EARTH_RADIUS_M)
        lon = self.longitude + math.degrees(
            x / (EARTH_RADIUS_M * math.cos(math.radians(self.latitude)))
        )
        return lat, lon

    def to_local(self, latitude: float, longitude: float) -> tuple[float, float]:
        """Local (east, north) metres of a fix."""
        y = math.radians(latitude - self.latitude) * EARTH_RADIUS_M
        x = (
            math.radians(longitude - self.longitude)
            * EARTH_RADIUS_M
            * math.cos(math.radians(self.latitude))
        )
        return x, y


def header(t: float, frame_id: str) -> Any:
    return message("std_msgs/msg/Header", stamp=ros_time(t), frame_id=frame_id)


def _quaternion(yaw: float) -> Any:
    return message(
        "geometry_msgs/msg/Quaternion", x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)
    )


def yaw_from_quaternion(q: Any) -> float:
    """Heading (rad) of an orientation quaternion (roll and pitch ignored)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _vector(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Any:
    return message("geometry_msgs/msg/Vector3", x=float(x), y=float(y), z=float(z))


def _covariance(diagonal: float, n: int = 3) -> np.ndarray:
    out = np.zeros((n, n))
    np.fill_diagonal(out, diagonal)
    return out.ravel()


# ---------------------------------------------------------------- images
def image_msg(rgb: np.ndarray, t: float, frame_id: str = "camera") -> Any:
    """``sensor_msgs/Image`` (rgb8) of an RGB uint8 array."""
    h, w = rgb.shape[:2]
    data = np.ascontiguousarray(rgb, dtype=np.uint8).reshape(-1)
    return message(
        "sensor_msgs/msg/Image", header=header(t, frame_id), height=h, width=w,
        encoding="rgb8", is_bigendian=0, step=w * 3, data=data,
    )  # fmt: skip


def compressed_image(
    rgb: np.ndarray, t: float, frame_id: str = "camera", fmt: str = "jpeg", quality: int = 90
) -> Any:
    """``sensor_msgs/CompressedImage`` of an RGB uint8 array: ``jpeg`` (small) or ``png``
    (lossless: a bag replayed sees the very pixels the navigator saw)."""
    import cv2

    bgr = cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)
    if fmt == "png":  # stored, not deflated: the bag's zstd chunks compress it as well, faster
        ok, data = cv2.imencode(".png", bgr, [cv2.IMWRITE_PNG_COMPRESSION, 0])
    else:
        ok, data = cv2.imencode(".jpg", bgr, [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:
        raise ValueError(f"the frame could not be encoded as {fmt}")
    return message(
        "sensor_msgs/msg/CompressedImage", header=header(t, frame_id), format=fmt,
        data=data.reshape(-1),
    )  # fmt: skip


def image_from_msg(msg: Any) -> np.ndarray:
    """RGB uint8 (H, W, 3) of an ``Image`` (rgb8, bgr8, rgba8, bgra8, mono8) or a
    ``CompressedImage`` (JPEG, PNG); ValueError for anything else."""
    import cv2

    if msg.__msgtype__.endswith("CompressedImage"):
        bgr = cv2.imdecode(np.asarray(msg.data, np.uint8), cv2.IMREAD_COLOR)
        if bgr is None:
            raise ValueError(f"compressed image in format '{msg.format}' could not be decoded")
        return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    channels = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}
    n = channels.get(msg.encoding)
    if n is None:
        raise ValueError(f"image encoding '{msg.encoding}' is not one of {sorted(channels)}")
    data = np.asarray(msg.data, np.uint8)
    if msg.step < msg.width * n or data.size < msg.step * msg.height:
        raise ValueError(f"image of {data.size} bytes is too small for its size and step")
    rows = data[: msg.step * msg.height].reshape(msg.height, msg.step)[:, : msg.width * n]
    img = rows.reshape(msg.height, msg.width, n)
    convert = {
        "bgr8": cv2.COLOR_BGR2RGB, "rgba8": cv2.COLOR_RGBA2RGB,
        "bgra8": cv2.COLOR_BGRA2RGB, "mono8": cv2.COLOR_GRAY2RGB,
    }.get(msg.encoding)  # fmt: skip
    return np.ascontiguousarray(img if convert is None else cv2.cvtColor(img, convert))


# ---------------------------------------------------------------- camera model
def camera_info(config: CameraConfig, t: float, frame_id: str = "camera") -> Any:
    """``sensor_msgs/CameraInfo`` of our pinhole camera (no distortion)."""
    f = (config.width / 2.0) / math.tan(math.radians(config.hfov_deg) / 2.0)
    cx, cy = (config.width - 1) / 2.0, (config.height - 1) / 2.0
    k = np.array([f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0])
    p = np.array([f, 0.0, cx, 0.0, 0.0, f, cy, 0.0, 0.0, 0.0, 1.0, 0.0])
    roi = message(
        "sensor_msgs/msg/RegionOfInterest", x_offset=0, y_offset=0, height=0, width=0,
        do_rectify=False,
    )  # fmt: skip
    return message(
        "sensor_msgs/msg/CameraInfo", header=header(t, frame_id), height=config.height,
        width=config.width, distortion_model="plumb_bob", d=np.zeros(5), k=k,
        r=np.eye(3).ravel(), p=p, binning_x=0, binning_y=0, roi=roi,
    )  # fmt: skip


def camera_config_from_info(info: Any, mount: CameraConfig) -> CameraConfig:
    """Our camera: intrinsics from ``CameraInfo``, mounting (height, pitch, ...) from ``mount``.

    Our model is a distortion-free pinhole with square pixels and the principal point at
    the image centre: a camera far from that (rectify first) is refused with ConfigError.
    """
    k = np.asarray(info.k, float).reshape(3, 3)
    w, h = int(info.width), int(info.height)
    fx, fy, cx, cy = k[0, 0], k[1, 1], k[0, 2], k[1, 2]
    if w < 8 or h < 8 or fx <= 0:
        raise ConfigError(f"camera_info gives a {w}x{h} image with fx={fx}; publish a calibration.")
    centred = abs(cx - (w - 1) / 2) <= 0.02 * w + 1 and abs(cy - (h - 1) / 2) <= 0.02 * h + 1
    if abs(fx - fy) > 0.02 * fx or not centred:
        raise ConfigError(
            f"camera_info has fx={fx:.1f}, fy={fy:.1f}, principal point ({cx:.1f}, {cy:.1f}) "
            f"for {w}x{h}: adverbnav needs square pixels and a centred principal point; "
            "subscribe to a rectified, centred image (image_proc) instead."
        )
    from dataclasses import replace

    hfov = math.degrees(2.0 * math.atan((w / 2.0) / fx))
    return replace(mount, width=w, height=h, hfov_deg=hfov)


# ---------------------------------------------------------------- measurements
def navsat(x: float, y: float, t: float, datum: Datum, std_m: float, frame: str = "gps") -> Any:
    lat, lon = datum.to_fix(x, y)
    status = message("sensor_msgs/msg/NavSatStatus", status=0, service=1)
    return message(
        "sensor_msgs/msg/NavSatFix", header=header(t, frame), status=status, latitude=lat,
        longitude=lon, altitude=0.0, position_covariance=_covariance(std_m**2),
        position_covariance_type=2,
    )  # fmt: skip


def imu(yaw: float, t: float, std_rad: float, frame: str = "imu") -> Any:
    """``sensor_msgs/Imu`` with the heading only (rates and accelerations marked unknown)."""
    unknown = np.zeros(9)
    unknown[0] = -1.0
    return message(
        "sensor_msgs/msg/Imu", header=header(t, frame), orientation=_quaternion(yaw),
        orientation_covariance=_covariance(std_rad**2), angular_velocity=_vector(),
        angular_velocity_covariance=unknown, linear_acceleration=_vector(),
        linear_acceleration_covariance=unknown,
    )  # fmt: skip


def odometry(
    speed: float, t: float, std: float, pose: tuple[float, float, float] | None = None
) -> Any:
    """``nav_msgs/Odometry``: the forward speed; the pose when given (else covariance -1)."""
    x, y, yaw = pose or (0.0, 0.0, 0.0)
    pose_cov = np.zeros(36)
    if pose is None:
        pose_cov[0] = -1.0
    point = message("geometry_msgs/msg/Point", x=float(x), y=float(y), z=0.0)
    twist_cov = np.zeros(36)
    twist_cov[0] = std**2
    return message(
        "nav_msgs/msg/Odometry", header=header(t, "odom"), child_frame_id="base_link",
        pose=message(
            "geometry_msgs/msg/PoseWithCovariance",
            pose=message("geometry_msgs/msg/Pose", position=point, orientation=_quaternion(yaw)),
            covariance=pose_cov,
        ),
        twist=message(
            "geometry_msgs/msg/TwistWithCovariance",
            twist=message("geometry_msgs/msg/Twist", linear=_vector(speed), angular=_vector()),
            covariance=twist_cov,
        ),
    )  # fmt: skip


def sensor_messages(
    measurements: list[Measurement], datum: Datum, noise: Any
) -> list[tuple[str, Any, float]]:
    """(stream, message, stamp) for every sample: ``fix`` (NavSatFix) for a position, ``imu``
    for a heading, ``odom`` for a speed; ``noise`` gives ``gnss_std_m``, ``heading_std_rad``
    and ``speed_std`` (the simulator's PlantConfig) for the covariances."""
    out = []
    for m in measurements:
        if m.x is not None and m.y is not None:
            out.append(("fix", navsat(m.x, m.y, m.t, datum, noise.gnss_std_m), m.t))
        if m.yaw is not None:
            out.append(("imu", imu(m.yaw, m.t, noise.heading_std_rad), m.t))
        if m.speed is not None:
            out.append(("odom", odometry(m.speed, m.t, noise.speed_std), m.t))
    return out


def measurement_from_msg(msg: Any, datum: Datum, odom_pose: bool = False) -> Measurement:
    """One navigator ``Measurement`` of a NavSatFix (position), Imu (heading) or Odometry
    (speed; also position and heading with ``odom_pose``). ValueError for a fix without one."""
    kind = msg.__msgtype__.split("/")[-1]
    t = stamp_seconds(msg.header.stamp)
    if kind == "NavSatFix":
        if msg.status.status < 0 or not (
            math.isfinite(msg.latitude) and math.isfinite(msg.longitude)
        ):
            raise ValueError("GNSS reports no fix")
        x, y = datum.to_local(msg.latitude, msg.longitude)
        return Measurement(t=t, x=x, y=y)
    if kind == "Imu":
        if msg.orientation_covariance[0] < 0:
            raise ValueError("IMU reports no orientation")
        return Measurement(t=t, yaw=yaw_from_quaternion(msg.orientation))
    if kind == "Odometry":
        speed = float(msg.twist.twist.linear.x)
        if odom_pose and msg.pose.covariance[0] >= 0:
            p = msg.pose.pose
            yaw = yaw_from_quaternion(p.orientation)
            return Measurement(t=t, x=p.position.x, y=p.position.y, yaw=yaw, speed=speed)
        return Measurement(t=t, speed=speed)
    raise ValueError(f"no measurement in a {kind}")


# ---------------------------------------------------------------- commands
def _targets(u: np.ndarray, state: np.ndarray, dt: float, params: VehicleParams) -> tuple:
    speed = float(np.clip(state[3] + u[0] * dt, -params.max_speed, params.max_speed))
    steer = float(np.clip(state[4] + u[1] * dt, -params.max_steer, params.max_steer))
    return speed, steer


def twist_from_command(u: np.ndarray, state: np.ndarray, dt: float, params: VehicleParams) -> Any:
    """``geometry_msgs/Twist`` for the command ``u`` = (accel, steer rate) from ``state``."""
    speed, steer = _targets(u, state, dt, params)
    yaw_rate = speed * math.tan(steer) / params.wheelbase
    return message("geometry_msgs/msg/Twist", linear=_vector(speed), angular=_vector(z=yaw_rate))


def ackermann_from_command(
    u: np.ndarray, state: np.ndarray, dt: float, params: VehicleParams, t: float
) -> Any:
    """``ackermann_msgs/AckermannDriveStamped`` for ``u``: the target speed and steering angle,
    with the rates as ackermann_msgs defines them, absolute limits (``|accel|``,
    ``|steer rate|``; the target carries the direction)."""
    speed, steer = _targets(u, state, dt, params)
    drive = message(
        "ackermann_msgs/msg/AckermannDrive", steering_angle=steer,
        steering_angle_velocity=abs(float(u[1])), speed=speed, acceleration=abs(float(u[0])),
        jerk=0.0,
    )  # fmt: skip
    return message(
        "ackermann_msgs/msg/AckermannDriveStamped", header=header(t, "base_link"), drive=drive
    )


def ackermann_stop(t: float, brake: float, steer: float = 0.0) -> Any:
    """``AckermannDriveStamped`` that stops: speed 0 at deceleration ``brake`` (m/s^2), the
    steering angle ``steer`` held."""
    drive = message(
        "ackermann_msgs/msg/AckermannDrive", steering_angle=steer, steering_angle_velocity=0.0,
        speed=0.0, acceleration=abs(brake), jerk=0.0,
    )  # fmt: skip
    return message(
        "ackermann_msgs/msg/AckermannDriveStamped", header=header(t, "base_link"), drive=drive
    )


def action_from_twist(
    twist: Any, state: np.ndarray, dt: float, params: VehicleParams, min_speed: float = 0.05
) -> np.ndarray:
    """(accel, steer rate) that reach the twist's speed and curvature within ``dt`` from
    ``state``; below ``min_speed`` the curvature is undefined and the steering is held."""
    speed = float(twist.linear.x)
    accel = (speed - float(state[3])) / dt
    if abs(speed) < min_speed:
        steer_rate = 0.0
    else:
        steer = math.atan(float(twist.angular.z) * params.wheelbase / speed)
        steer_rate = (float(np.clip(steer, -params.max_steer, params.max_steer)) - state[4]) / dt
    return np.array(
        [
            float(np.clip(accel, -params.max_brake, params.max_accel)),
            float(np.clip(steer_rate, -params.max_steer_rate, params.max_steer_rate)),
        ]
    )


def action_from_ackermann(
    msg: Any, state: np.ndarray, dt: float, params: VehicleParams
) -> np.ndarray:
    """(accel, steer rate) that reach an ``AckermannDrive``'s speed and steering angle within
    ``dt`` from ``state``, each rate within the message's limit (ackermann_msgs: a positive
    ``acceleration`` / ``steering_angle_velocity`` is an absolute limit, 0 means as fast as
    the car can); the car's own limits apply last."""
    drive = msg.drive
    accel = (float(drive.speed) - float(state[3])) / dt
    steer = float(np.clip(drive.steering_angle, -params.max_steer, params.max_steer))
    steer_rate = (steer - float(state[4])) / dt
    if drive.acceleration:
        accel = float(np.clip(accel, -abs(drive.acceleration), abs(drive.acceleration)))
    if drive.steering_angle_velocity:
        limit = abs(drive.steering_angle_velocity)
        steer_rate = float(np.clip(steer_rate, -limit, limit))
    return np.array(
        [
            float(np.clip(accel, -params.max_brake, params.max_accel)),
            float(np.clip(steer_rate, -params.max_steer_rate, params.max_steer_rate)),
        ]
    )


# ---------------------------------------------------------------- navigator outputs
def occupancy_grid(
    occupancy: np.ndarray, resolution: float, origin_xy: tuple[float, float], t: float
) -> Any:
    """``nav_msgs/OccupancyGrid`` in ``base_link`` from an int8 (ny, nx) array (0 free,
    100 blocked, -1 unknown), rows along y, columns along x."""
    ny, nx = occupancy.shape
    origin = message(
        "geometry_msgs/msg/Pose",
        position=message("geometry_msgs/msg/Point", x=origin_xy[0], y=origin_xy[1], z=0.0),
        orientation=_quaternion(0.0),
    )
    info = message(
        "nav_msgs/msg/MapMetaData", map_load_time=ros_time(t), resolution=float(resolution),
        width=nx, height=ny, origin=origin,
    )  # fmt: skip
    return message(
        "nav_msgs/msg/OccupancyGrid", header=header(t, "base_link"), info=info,
        data=np.ascontiguousarray(occupancy, np.int8).reshape(-1),
    )  # fmt: skip


def json_string(value: Any) -> Any:
    """``std_msgs/String`` holding ``value`` as JSON."""
    return message("std_msgs/msg/String", data=json.dumps(value, default=_plain))


def _plain(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON")
