"""rosbag2 MCAP written; MCAP files and rosbag2 folders (MCAP, sqlite3) read back."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from adverbnav.bus import convert
from adverbnav.bus.types import TYPESTORE
from adverbnav.control.vehicle import VehicleParams
from adverbnav.errors import DatasetError
from adverbnav.record.bag import BagWriter, read_bag


def _messages() -> list[tuple[str, object, float]]:
    rgb = np.random.default_rng(0).integers(0, 255, (12, 16, 3), dtype=np.uint8)
    twist = convert.twist_from_command(
        np.array([0.5, 0.1]), np.array([0, 0, 0, 1.0, 0.0]), 0.1, VehicleParams()
    )
    return [
        ("/camera/image_raw/compressed", convert.compressed_image(rgb, 0.1, fmt="png"), 0.1),
        ("/odom", convert.odometry(1.0, 0.12, 0.02), 0.12),
        ("/cmd_vel", twist, 0.15),
        ("/adverbnav/events", convert.json_string({"kind": "landmark"}), 0.2),
    ]


def _cdr(msg) -> bytes:
    return bytes(TYPESTORE.serialize_cdr(msg, msg.__msgtype__))


def test_mcap_round_trip_and_independent_reader(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    writer = BagWriter(path)
    for topic, msg, t in _messages():
        writer.write(topic, msg, t)
    writer.close()
    back = list(read_bag(path))
    assert [(m.topic, m.log_time_ns) for m in back] == [
        (topic, int(round(t * 1e9))) for topic, _, t in _messages()
    ]
    for (_, msg, _), got in zip(_messages(), back, strict=True):
        assert _cdr(got.message) == _cdr(msg)
    from mcap_ros2.reader import read_ros2_messages  # the reader ros2 bag and Foxglove share

    decoded = {m.channel.topic: m.ros_msg for m in read_ros2_messages(str(path))}
    assert decoded["/odom"].twist.twist.linear.x == 1.0
    assert decoded["/camera/image_raw/compressed"].format == "png"
    from mcap.reader import make_reader

    with open(path, "rb") as handle:
        header = make_reader(handle).get_header()
    assert header.profile == "ros2"


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_rosbag2_folders_are_read(tmp_path: Path, storage: str) -> None:
    from rosbags.rosbag2 import StoragePlugin, Writer

    folder = tmp_path / f"bag_{storage}"
    plugin = StoragePlugin.SQLITE3 if storage == "sqlite3" else StoragePlugin.MCAP
    with Writer(folder, version=9, storage_plugin=plugin) as writer:
        connections = {}
        for topic, msg, t in _messages():
            if topic not in connections:
                connections[topic] = writer.add_connection(
                    topic, msg.__msgtype__, typestore=TYPESTORE
                )
            writer.write(connections[topic], int(round(t * 1e9)), _cdr(msg))
    back = list(read_bag(folder))
    assert [m.topic for m in back] == [topic for topic, _, _ in _messages()]
    assert _cdr(back[2].message) == _cdr(_messages()[2][1])
    only = list(read_bag(folder, topics={"/odom"}))
    assert [m.topic for m in only] == ["/odom"]


def test_not_a_bag_is_one_sentence(tmp_path: Path) -> None:
    with pytest.raises(DatasetError, match="does not exist"):
        list(read_bag(tmp_path / "missing.mcap"))
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"this is not mcap")
    with pytest.raises(DatasetError, match="not a readable MCAP"):
        list(read_bag(junk))
    with pytest.raises(DatasetError, match="cannot be read"):
        list(read_bag(tmp_path))


def test_background_writer_encodes_in_its_thread(tmp_path: Path) -> None:
    path = tmp_path / "bg.mcap"
    writer = BagWriter(path, background=True)
    rgb = np.full((8, 8, 3), 7, np.uint8)
    for i in range(20):
        writer.write("/cam", lambda i=i: convert.compressed_image(rgb, i * 0.1, fmt="png"), i * 0.1)
    writer.close()
    assert writer.error is None
    back = list(read_bag(path))
    assert len(back) == 20 and back[-1].log_time_ns == int(round(1.9e9))
    assert np.array_equal(convert.image_from_msg(back[0].message), rgb)


def test_a_file_that_is_not_a_bag_is_one_sentence(tmp_path: Path) -> None:
    garbage = tmp_path / "x.mcap"
    garbage.write_text("x")
    with pytest.raises(DatasetError, match="not a readable MCAP file"):
        list(read_bag(garbage))
