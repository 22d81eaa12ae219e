"""Topic names and types of adverbnav on the ROS 2 graph (ROS conventions as defaults)."""

from __future__ import annotations

from dataclasses import dataclass, fields

__all__ = ["Topics"]


@dataclass(frozen=True)
class Topics:
    """Every topic name the nodes use; each can be renamed (``--topic NAME=/new/name``)."""

    camera: str = "/camera/image_raw"
    """Camera frames, ``sensor_msgs/Image`` (``--camera-type raw``)."""
    camera_compressed: str = "/camera/image_raw/compressed"
    """Camera frames, ``sensor_msgs/CompressedImage`` (``--camera-type compressed``)."""
    camera_info: str = "/camera/camera_info"
    """``sensor_msgs/CameraInfo``: the camera model."""
    odom: str = "/odom"
    """``nav_msgs/Odometry``: forward speed (and the pose with ``--odom-pose``)."""
    fix: str = "/fix"
    """``sensor_msgs/NavSatFix``: position."""
    imu: str = "/imu"
    """``sensor_msgs/Imu``: heading (orientation)."""
    instruction: str = "/adverbnav/instruction"
    """``std_msgs/String``: a new instruction in words."""
    cmd_vel: str = "/cmd_vel"
    """``geometry_msgs/Twist``: speed and yaw rate commanded."""
    ackermann: str = "/ackermann_cmd"
    """``ackermann_msgs/AckermannDriveStamped`` (with ``--ackermann``)."""
    status: str = "/adverbnav/status"
    """``std_msgs/String`` (JSON): leg, status, speed cap, estimate, per step."""
    plan: str = "/adverbnav/plan"
    """``std_msgs/String`` (JSON, latched): the current plan."""
    events: str = "/adverbnav/events"
    """``std_msgs/String`` (JSON): landmarks, leg switches, stops, failures, watchdog."""
    overlay: str = "/adverbnav/overlay"
    """``sensor_msgs/Image``: the camera frame beside its segmentation."""
    overlay_compressed: str = "/adverbnav/overlay/compressed"
    """``sensor_msgs/CompressedImage`` (JPEG) of the overlay, in bags."""
    estimate: str = "/adverbnav/estimate"
    """``nav_msgs/Odometry`` in ``world``: the MHE's pose and speed."""
    grid: str = "/adverbnav/grid"
    """``nav_msgs/OccupancyGrid`` in ``base_link``: 0 preferred terrain, 100 not, -1 unseen."""
    clock: str = "/clock"
    """``rosgraph_msgs/Clock``: simulated time (``sim serve``)."""

    def renamed(self, pairs: list[str]) -> Topics:
        """A copy with ``NAME=/topic`` pairs applied; ValueError names a bad pair."""
        from dataclasses import replace

        known = {f.name for f in fields(self)}
        changes = {}
        for pair in pairs:
            name, sep, topic = pair.partition("=")
            if not sep or name not in known or not topic:
                raise ValueError(
                    f"--topic '{pair}' must be NAME=/topic with NAME one of {', '.join(sorted(known))}"
                )
            changes[name] = topic
        return replace(self, **changes)
