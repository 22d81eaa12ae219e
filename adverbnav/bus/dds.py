"""A small ROS 2-compatible node on Cyclone DDS: participant, QoS, publishers, subscriptions.

ROS 2 nodes are DDS participants; a topic ``/cmd_vel`` of ``geometry_msgs/msg/Twist`` is the
DDS topic ``rt/cmd_vel`` of type ``geometry_msgs::msg::dds_::Twist_`` (see ``types``). This
module opens one participant in ``ROS_DOMAIN_ID`` (0 when unset) and, unless the user has set
``CYCLONEDDS_URI``, configures Cyclone for the loopback only: interface ``lo``, multicast off,
``127.0.0.1`` as the discovery peer. QoS follows ROS 2's profiles: sensor data best effort
(keep last 5), everything else reliable (keep last 10), latched topics transient local.

Received samples are handed to the callback from Cyclone's listener thread as rosbags
messages; callers that do heavy work queue them (``drive`` and ``sim serve`` do).
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from adverbnav.bus.types import from_wire, idl_class, to_wire, topic_name
from adverbnav.errors import ConfigError

__all__ = ["LOOPBACK_URI", "Node", "QosProfile", "configure_loopback", "domain_id"]

LOOPBACK_URI = (
    "<CycloneDDS><Domain Id='any'><General><Interfaces><NetworkInterface name='lo'/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast>"
    "<MaxMessageSize>65000B</MaxMessageSize></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>"
    "<Peers><Peer address='127.0.0.1'/></Peers></Discovery>"
    "<Internal><SocketReceiveBufferSize min='default'/></Internal></Domain></CycloneDDS>"
)
"""Cyclone configuration for loopback-only traffic (used when ``CYCLONEDDS_URI`` is unset)."""


def configure_loopback() -> str:
    """Set ``CYCLONEDDS_URI`` to the loopback configuration unless the user set one; return it."""
    return os.environ.setdefault("CYCLONEDDS_URI", LOOPBACK_URI)


def domain_id() -> int:
    """``ROS_DOMAIN_ID`` from the environment (0 when unset)."""
    text = os.environ.get("ROS_DOMAIN_ID", "").strip() or "0"
    if not text.isdigit() or not 0 <= int(text) <= 232:
        raise ConfigError(
            f"ROS_DOMAIN_ID='{text}' is not a domain id; set it to a whole number 0..232."
        )
    return int(text)


@dataclass(frozen=True)
class QosProfile:
    """The few QoS settings ROS 2's profiles differ in."""

    reliable: bool = True
    """Reliable (commands, plans) or best effort (sensor streams)."""
    depth: int = 10
    """History kept (keep last)."""
    latched: bool = False
    """Transient local: a late subscriber gets the last sample (ROS 2 'latched')."""


SENSOR = QosProfile(reliable=False, depth=5)
"""ROS 2's ``qos_profile_sensor_data``."""
DEFAULT = QosProfile()
"""ROS 2's default profile (reliable, keep last 10, volatile)."""
LATCHED = QosProfile(depth=1, latched=True)
"""Reliable, transient local, keep last 1 (a camera_info or a plan)."""


def _qos(profile: QosProfile) -> Any:
    from cyclonedds.core import Policy, Qos
    from cyclonedds.util import duration

    reliability = (
        Policy.Reliability.Reliable(duration(seconds=1))
        if profile.reliable
        else Policy.Reliability.BestEffort
    )
    durability = Policy.Durability.TransientLocal if profile.latched else Policy.Durability.Volatile
    return Qos(
        reliability,
        durability,
        Policy.History.KeepLast(profile.depth),
        Policy.DataRepresentation(use_cdrv0_representation=True),
    )


class Node:
    """One DDS participant speaking ROS 2's names; ``close()`` ends it."""

    def __init__(self, name: str, namespace: str = "") -> None:
        configure_loopback()
        from cyclonedds.domain import DomainParticipant

        self.name = name
        self.namespace = namespace
        self._participant = DomainParticipant(domain_id())
        self._topics: dict[str, Any] = {}
        self._entities: list[Any] = []
        self._lock = threading.Lock()
        self._closed = False

    def _topic(self, name: str, msgtype: str) -> Any:
        from cyclonedds.topic import Topic

        dds_name = topic_name(name, self.namespace)
        if dds_name not in self._topics:
            self._topics[dds_name] = Topic(self._participant, dds_name, idl_class(msgtype))
        return self._topics[dds_name]

    def publisher(self, name: str, msgtype: str, qos: QosProfile = DEFAULT) -> Publisher:
        """A publisher of ``msgtype`` on ROS 2 topic ``name``."""
        from cyclonedds.pub import DataWriter

        writer = DataWriter(self._participant, self._topic(name, msgtype), qos=_qos(qos))
        self._entities.append(writer)
        return Publisher(writer, self._lock)

    def subscribe(
        self,
        name: str,
        msgtype: str,
        callback: Callable[[Any], None],
        qos: QosProfile = DEFAULT,
    ) -> Any:
        """Call ``callback(message)`` (a rosbags message) for every sample on ``name``."""
        from cyclonedds.core import Listener
        from cyclonedds.sub import DataReader

        sample_type = idl_class(msgtype)
        lock = threading.Lock()

        def drain(reader: Any) -> None:
            if reader is None:  # a callback before the reader's Python object exists
                return
            while not self._closed:
                with lock:
                    samples = reader.take(N=64)
                if not samples:
                    return
                for sample in samples:
                    if isinstance(sample, sample_type):  # not a writer's disposal notice
                        callback(from_wire(sample, msgtype))

        reader = DataReader(
            self._participant,
            self._topic(name, msgtype),
            qos=_qos(qos),
            listener=Listener(on_data_available=drain),
        )
        drain(reader)  # samples delivered while the reader was being made (latched ones)
        self._entities.append(reader)
        return reader

    def close(self) -> None:
        """Leave the DDS graph (idempotent)."""
        if self._closed:
            return
        self._closed = True
        self._entities.clear()
        self._topics.clear()
        self._participant = None

    def __enter__(self) -> Node:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class Publisher:
    """Writes rosbags messages as their DDS samples."""

    def __init__(self, writer: Any, lock: threading.Lock) -> None:
        self._writer = writer
        self._lock = lock

    @property
    def matched(self) -> int:
        """Number of subscriptions currently matched."""
        return len(self._writer.get_matched_subscriptions())

    def publish(self, msg: Any) -> None:
        sample = to_wire(msg)
        with self._lock:
            self._writer.write(sample)
