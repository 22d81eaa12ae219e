"""ROS 2 bags: write one MCAP file in rosbag2's layout, read MCAP files and rosbag2 folders.

``BagWriter`` writes what ``ros2 bag record`` with the MCAP storage writes: profile ``ros2``,
one schema per message type (``ros2msg`` definitions, dependencies appended), channels with
``cdr`` messages and their offered QoS, log time = the message's stamp. ``ros2 bag play``,
``ros2 bag info`` and Foxglove open it as it is.

``read_bag`` reads such a file, any MCAP file with ROS 2 CDR messages, or a rosbag2 folder
(``metadata.yaml`` with MCAP or sqlite3 storage) and yields messages in time order.
"""

from __future__ import annotations

import queue
import struct
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from adverbnav.bus.types import TYPESTORE
from adverbnav.errors import DatasetError
from adverbnav.lifeline import ctrl_c_noted

__all__ = ["BagMessage", "BagWriter", "read_bag"]

_RELIABLE_QOS = (
    "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n"
    "  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n"
    "  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n"
    "  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n"
    "  avoid_ros_namespace_conventions: false\n"
)


@dataclass(frozen=True)
class BagMessage:
    """One message read from a bag."""

    topic: str
    msgtype: str
    """ROS 2 type, e.g. ``sensor_msgs/msg/Image``."""
    log_time_ns: int
    message: Any
    """The rosbags message object."""


class BagWriter:
    """Writes ROS 2 messages into one MCAP file (rosbag2's MCAP storage layout).

    With ``background=True`` messages are queued and encoded, serialised and written by a
    thread of their own (a live node keeps its control loop free of image encoding); a message
    may then be given as a function that makes it.
    """

    def __init__(self, path: Path | str, background: bool = False) -> None:
        from mcap.writer import CompressionType, Writer

        self.path = Path(path)
        self._queue: queue.Queue | None = None
        self._thread: threading.Thread | None = None
        self.error: BaseException | None = None
        self._file = open(self.path, "wb")  # noqa: SIM115 (closed in close())
        self._writer = Writer(self._file, compression=CompressionType.ZSTD)
        self._writer.start(profile="ros2", library="adverbnav")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, tuple[int, str]] = {}
        self._sequence = 0
        self.count = 0
        if background:
            self._queue = queue.Queue(maxsize=2000)
            self._thread = threading.Thread(target=self._drain, name="bag-writer", daemon=True)
            self._thread.start()

    def _channel(self, topic: str, msgtype: str) -> int:
        known = self._channels.get(topic)
        if known is not None:
            if known[1] != msgtype:
                raise ValueError(f"topic {topic} already carries {known[1]}, not {msgtype}")
            return known[0]
        if msgtype not in self._schemas:
            text, _ = TYPESTORE.generate_msgdef(msgtype, ros_version=2)
            self._schemas[msgtype] = self._writer.register_schema(
                name=msgtype, encoding="ros2msg", data=text.encode()
            )
        channel = self._writer.register_channel(
            topic=topic, message_encoding="cdr", schema_id=self._schemas[msgtype],
            metadata={"offered_qos_profiles": _RELIABLE_QOS},
        )  # fmt: skip
        self._channels[topic] = (channel, msgtype)
        return channel

    def write(self, topic: str, msg: Any, t: float) -> None:
        """Record ``msg`` (a rosbags message, or a function making one) on ``topic`` at ``t`` s."""
        if self._queue is not None:
            # A KeyboardInterrupt raised inside put() can leave the queue's lock held, and
            # close() would then wait for it for ever: Ctrl-C is raised after the put.
            with ctrl_c_noted():
                self._queue.put((topic, msg, t))
            return
        self._write(topic, msg() if callable(msg) else msg, t)

    def _drain(self) -> None:
        while True:
            item = self._queue.get()
            if item is None:
                return
            topic, msg, t = item
            try:
                self._write(topic, msg() if callable(msg) else msg, t)
            except Exception as error:  # kept for close(); the control loop must not stop
                self.error = error

    def _write(self, topic: str, msg: Any, t: float) -> None:
        msgtype = msg.__msgtype__
        channel = self._channel(topic, msgtype)
        data = bytes(TYPESTORE.serialize_cdr(msg, msgtype))
        ns = int(round(t * 1e9))
        self._writer.add_message(channel, log_time=ns, data=data, publish_time=ns,
                                 sequence=self._sequence)  # fmt: skip
        self._sequence += 1
        self.count += 1

    def close(self) -> None:
        """Finish the file (summary, index); idempotent."""
        if self._file.closed:
            return
        if self._thread is not None:
            with ctrl_c_noted():
                self._queue.put(None)
            self._thread.join()
            self._thread = None
        try:
            self._writer.finish()
        finally:
            self._file.close()


def read_bag(path: Path | str, topics: set[str] | None = None) -> Iterator[BagMessage]:
    """Messages of a ROS 2 bag in log-time order: an ``.mcap`` file or a rosbag2 folder.

    Raises DatasetError naming the path when it is not a bag this can read.
    """
    path = Path(path)
    if path.is_dir():
        yield from _read_rosbag2(path, topics)
    elif path.is_file():
        yield from _read_mcap(path, topics)
    else:
        raise DatasetError(f"Bag '{path}' does not exist; give an .mcap file or a rosbag2 folder.")


def _read_mcap(path: Path, topics: set[str] | None) -> Iterator[BagMessage]:
    from mcap.exceptions import McapError
    from mcap.reader import make_reader

    with open(path, "rb") as handle:
        try:
            reader = make_reader(handle)
            for schema, channel, record in reader.iter_messages(
                topics=sorted(topics) if topics else None, log_time_order=True
            ):
                if channel.message_encoding != "cdr" or schema is None:
                    continue
                msgtype = _normalise(schema.name)
                if msgtype not in TYPESTORE.types:
                    _register(schema.name, schema.data.decode())
                msg = TYPESTORE.deserialize_cdr(record.data, msgtype)
                yield BagMessage(channel.topic, msgtype, record.log_time, msg)
        except (McapError, ValueError, EOFError, struct.error) as error:
            raise DatasetError(
                f"Bag '{path}' is not a readable MCAP file ({error}); record it with ros2 bag "
                "record -s mcap or give a rosbag2 folder."
            ) from None


def _read_rosbag2(path: Path, topics: set[str] | None) -> Iterator[BagMessage]:
    from rosbags.highlevel import AnyReader
    from rosbags.highlevel.anyreader import AnyReaderError
    from rosbags.rosbag2 import ReaderError

    if not (path / "metadata.yaml").is_file():
        raise DatasetError(
            f"Bag folder '{path}' cannot be read (no metadata.yaml); give a rosbag2 folder "
            "(MCAP or sqlite3 storage) or an .mcap file."
        )
    try:
        with AnyReader([path], default_typestore=TYPESTORE) as reader:
            wanted = [c for c in reader.connections if topics is None or c.topic in topics]
            for connection, timestamp, raw in reader.messages(connections=wanted):
                msg = reader.deserialize(raw, connection.msgtype)
                yield BagMessage(connection.topic, connection.msgtype, timestamp, msg)
    except (ReaderError, AnyReaderError) as error:
        raise DatasetError(
            f"Bag folder '{path}' cannot be read ({error}); give a rosbag2 folder with "
            "metadata.yaml (MCAP or sqlite3 storage) or an .mcap file."
        ) from None


def _normalise(name: str) -> str:
    parts = name.split("/")
    return f"{parts[0]}/msg/{parts[1]}" if len(parts) == 2 else name


def _register(name: str, text: str) -> None:
    from rosbags.typesys import get_types_from_msg

    TYPESTORE.register(get_types_from_msg(text.split("\n=====")[0], _normalise(name)))
