"""`adverbnav drive --bus ros2`, `adverbnav sim serve --bus ros2`, `adverbnav replay BAG`."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from adverbnav.errors import ConfigError, PlanError
from adverbnav.inputs import bounded_float, bounded_int, check_output_folder, seed

__all__ = ["add_live_options", "open_live_view", "register"]


def _topics(args: argparse.Namespace):
    from adverbnav.bus.topics import Topics

    try:
        return Topics().renamed(args.topic or [])
    except ValueError as error:
        raise ConfigError(f"{error}.") from None


def _datum(text: str | None):
    from adverbnav.bus.convert import Datum

    if text is None:
        return None
    try:
        lat, lon = (float(v) for v in text.split(","))
    except ValueError:
        raise ConfigError(
            f"--datum '{text}' must be LAT,LON in degrees, e.g. 45.5,-73.6."
        ) from None
    return Datum(lat, lon)


def _pilot_settings(args: argparse.Namespace):
    from adverbnav.bus.pilot import PilotSettings
    from adverbnav.geometry.camera import CameraConfig

    mount = CameraConfig(
        height_m=args.camera_height, pitch_deg=args.camera_pitch,
        forward_m=args.camera_forward, lateral_m=args.camera_lateral,
    )  # fmt: skip
    return PilotSettings(mount=mount, datum=_datum(args.datum), odom_pose=args.odom_pose)


def _plan(args: argparse.Namespace):
    """The plan from --plan FILE, --instruction or --audio; None to wait for one on the bus."""
    from adverbnav.plan import Plan

    if args.plan is not None:
        if args.instruction or args.audio:
            raise ConfigError("Give one of --plan FILE, --instruction TEXT or --audio FILE.")
        path = Path(args.plan)
        if not path.is_file():
            raise PlanError(f"Plan file '{path}' does not exist; write one with `adverbnav parse`.")
        return Plan.from_json(path.read_text())
    if args.instruction is None and args.audio is None:
        return None
    from adverbnav.language.commands import instruction_plan as _instruction_plan

    return _instruction_plan(args)[1]


def _drive(args: argparse.Namespace) -> int:
    from adverbnav.bus.drive import DriveNode, DriveSettings
    from adverbnav.perception.segmenter import create

    if args.bus != "ros2":
        raise ConfigError(f"--bus {args.bus} is not supported; use --bus ros2.")
    check_output_folder(args.out, "--out")
    from adverbnav.language.commands import open_parser

    settings = DriveSettings(
        topics=_topics(args), camera_type=args.camera_type, pilot=_pilot_settings(args),
        ackermann=args.ackermann, max_time_s=args.max_time, exit_on_silence_s=args.exit_on_silence,
        camera_info_timeout_s=args.camera_info_timeout, watchdog_s=args.watchdog,
    )  # fmt: skip
    from adverbnav.voice.options import voice_config, voice_lines

    voice = voice_config(args)  # a bad --say is one sentence before the node starts
    if voice is not None and voice.listen:
        from adverbnav.language.microphone import open_sounddevice

        open_sounddevice()  # no microphone library: one sentence, before the node starts
    plan = _plan(args)
    if plan is not None:
        print(plan.readback(), flush=True)
    else:
        print(f"waiting for an instruction on {settings.topics.instruction}", flush=True)
    parser = open_parser(args)  # for instructions arriving on the bus
    live = open_live_view(args)
    segmenter = create(args.segmenter)
    try:
        node = DriveNode(segmenter, plan, settings, parse=parser.parse, live=live, voice=voice)
        summary, folder = node.run(Path(args.out))
    finally:
        segmenter.close()
        parser.close()
        if live is not None:
            live.close()
    lat = summary["frame_to_cmd_ms"]["median"]
    lat_text = "-" if lat is None else f"{lat:.1f} ms"
    print(f"Ended: {summary['end']} ({summary['status']}) after {summary['steps']} frames; "
          f"frame -> cmd_vel median {lat_text}")  # fmt: skip
    for line in voice_lines(summary.get("voice")):
        print(line)
    print(f"Run folder: {folder}")
    return 0 if summary["end"] in ("plan ended", "sensors silent", "time limit") else 1


def add_live_options(cmd: argparse.ArgumentParser) -> None:
    """``--foxglove [PORT]``: the live view (on run, demo and drive)."""
    cmd.add_argument("--foxglove", nargs="?", type=bounded_int(1, 65535), const=8765, default=None,
                     metavar="PORT", help="live Foxglove view on 127.0.0.1 (default port 8765)")  # fmt: skip


def open_live_view(args: argparse.Namespace):
    """The Foxglove view ``--foxglove`` asked for, or None."""
    if getattr(args, "foxglove", None) is None:
        return None
    from adverbnav.live.foxglove import LiveView

    view = LiveView(port=args.foxglove)
    print(f"Foxglove: ws://127.0.0.1:{view.port}", flush=True)
    return view


def _serve(args: argparse.Namespace) -> int:
    from adverbnav.bus.convert import Datum
    from adverbnav.bus.robot import RobotSettings, SimRobot

    if args.bus != "ros2":
        raise ConfigError(f"--bus {args.bus} is not supported; use --bus ros2.")
    check_output_folder(args.out, "--out")
    settings = RobotSettings(
        topics=_topics(args), camera_type=args.camera_type, command=args.command,
        datum=_datum(args.datum) or Datum(), max_time_s=args.max_time,
    )  # fmt: skip
    robot = SimRobot(args.scenario, args.seed, settings)
    print(f"serving {args.scenario} (seed {args.seed}) on ROS 2 domain; waiting for commands",
          flush=True)  # fmt: skip
    summary, folder = robot.run(Path(args.out))
    outcome = "success" if summary["success"] else f"failed ({summary['failure_cause']})"
    print(f"Result: {outcome} after {summary['time_s']:.1f} s and {summary['distance_m']:.1f} m")
    print(f"Run folder: {folder}")
    return 0 if summary["success"] else 1


def _replay(args: argparse.Namespace) -> int:
    from adverbnav.bus.replay import ReplaySettings, replay
    from adverbnav.perception.segmenter import create

    check_output_folder(args.out, "--out")
    settings = ReplaySettings(topics=_topics(args), pilot=_pilot_settings(args),
                              video=not args.no_video)  # fmt: skip
    plan = _plan(args)
    if plan is None:
        raise ConfigError("Give the plan to replay with --plan FILE, --instruction or --audio.")
    segmenter = create(args.segmenter)
    try:
        summary, folder = replay(Path(args.bag), plan, segmenter, Path(args.out), settings)
    finally:
        segmenter.close()
    print(json.dumps({k: summary[k] for k in ("frames", "compared", "max_speed_diff",
                                              "max_yaw_rate_diff", "status")}))  # fmt: skip
    print(f"Run folder: {folder}")
    return 0


def _bus_options(cmd: argparse.ArgumentParser) -> None:
    cmd.add_argument("--bus", default="ros2", choices=("ros2",), help="the robot's bus")
    cmd.add_argument("--topic", action="append", metavar="NAME=/TOPIC",
                     help="rename a topic (e.g. camera=/front/image); repeatable")  # fmt: skip
    cmd.add_argument("--camera-type", choices=("raw", "compressed"), default="raw",
                     help="sensor_msgs/Image or CompressedImage")  # fmt: skip
    cmd.add_argument("--datum", help="GNSS origin LAT,LON (default: the first fix)")


def _camera_options(cmd: argparse.ArgumentParser) -> None:
    cmd.add_argument(
        "--camera-height",
        type=bounded_float(0.0, 10.0, low_open=True),
        default=0.28,
        help="camera height (m)",
    )
    cmd.add_argument(
        "--camera-pitch", type=bounded_float(-90.0, 90.0), default=12.0, help="downward pitch (deg)"
    )
    cmd.add_argument(
        "--camera-forward",
        type=bounded_float(-10.0, 10.0),
        default=0.20,
        help="ahead of rear axle (m)",
    )
    cmd.add_argument(
        "--camera-lateral", type=bounded_float(-10.0, 10.0), default=0.0, help="left of centre (m)"
    )
    cmd.add_argument("--odom-pose", action="store_true",
                     help="take position and heading from odometry too")  # fmt: skip


def _plan_options(cmd: argparse.ArgumentParser) -> None:
    from adverbnav.language.commands import add_asr_options, add_llm_options

    cmd.add_argument("--instruction", help="the instruction as text")
    cmd.add_argument("--audio", help="the instruction as an audio file")
    cmd.add_argument("--plan", help="a plan JSON file")
    cmd.add_argument("--segmenter", default="lseg-mini", help="segmenter (default: lseg-mini)")
    cmd.add_argument("--out", default="runs", help="folder for run folders (default: runs)")
    cmd.add_argument("--config", help="speed tiers (TOML or YAML)")
    add_llm_options(cmd)
    add_asr_options(cmd)


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``drive``, ``replay`` and ``sim serve``."""
    drive = sub.add_parser("drive", help="the navigator as a ROS 2 node (DDS)")
    _plan_options(drive)
    _bus_options(drive)
    _camera_options(drive)
    drive.add_argument("--ackermann", action="store_true", help="also publish Ackermann commands")
    drive.add_argument("--max-time", type=bounded_float(0.0, 86400.0, low_open=True), default=None,
                       help="end after this much robot time (s)")  # fmt: skip
    drive.add_argument("--watchdog", type=bounded_float(0.0, 60.0, low_open=True), default=0.5, metavar="S",
                       help="zero command after this much sensor silence (s, default 0.5)")  # fmt: skip
    drive.add_argument("--camera-info-timeout", type=bounded_float(0.0, 3600.0, low_open=True), default=60.0, metavar="S",
                       help="longest wait for the first CameraInfo (s)")  # fmt: skip
    drive.add_argument("--exit-on-silence", type=bounded_float(0.0, 86400.0, low_open=True), default=None, metavar="S",
                       help="end when every sensor is silent this long (s)")  # fmt: skip
    drive.add_argument("--say", action="append", default=[], metavar="T:FILE",
                       help="feed an audio clip to the listener T s of robot time after the "
                       "first frame (repeatable)")  # fmt: skip
    drive.add_argument("--listen", action="store_true",
                       help="listen to the microphone while driving (stop, go, changes of plan)")  # fmt: skip
    add_live_options(drive)
    drive.set_defaults(func=_drive)

    rep = sub.add_parser("replay", help="run the navigator open-loop over a ROS 2 bag")
    rep.add_argument("bag", help="an .mcap file or a rosbag2 folder (MCAP or sqlite3)")
    rep.add_argument("--no-video", action="store_true", help="skip the overlay video")
    _plan_options(rep)
    _bus_options(rep)
    _camera_options(rep)
    rep.set_defaults(func=_replay)

    sim = sub.choices.get("sim")
    actions = [
        a for a in (sim._actions if sim else []) if isinstance(a, argparse._SubParsersAction)
    ]
    if not actions:
        return
    serve = actions[0].add_parser("serve", help="the simulator as a ROS 2 robot (DDS)")
    serve.add_argument("--scenario", required=True, help="shipped scenario name or a YAML file")
    serve.add_argument("--seed", type=seed, default=0, help="simulator seed")
    serve.add_argument(
        "--max-time",
        type=bounded_float(0.0, 86400.0, low_open=True),
        default=None,
        help="simulated seconds at most",
    )
    serve.add_argument("--out", default="runs", help="folder for run folders (default: runs)")
    serve.add_argument("--command", choices=("twist", "ackermann"), default="twist",
                       help="obey cmd_vel (Twist) or Ackermann commands")  # fmt: skip
    _bus_options(serve)
    serve.set_defaults(func=_serve)
