"""ROS 2 message types on DDS: names, classes and the conversion between both worlds.

Message definitions come from ``rosbags`` (ROS 2 Humble's standard interfaces, plus
``ackermann_msgs`` registered from its ``.msg`` text). For the wire, each type gets a
``cyclonedds`` ``IdlStruct`` built from the same field list, named as ROS 2 names it in DDS:

    sensor_msgs/msg/Image  ->  type  sensor_msgs::msg::dds_::Image_
    /camera/image_raw      ->  topic rt/camera/image_raw

Both sides serialise to plain (XCDR1) CDR, little endian, byte for byte what ``rosbags``
writes into a bag (``tests/bus/test_types.py`` proves it per type). ``uint8[]``/``int8[]``
fields travel as ``bytes`` (the same wire layout, one copy instead of a Python list).
"""

from __future__ import annotations

import re
from functools import cache
from typing import Any

import numpy as np

from adverbnav.errors import ConfigError

__all__ = [
    "TYPESTORE",
    "dds_type_name",
    "from_wire",
    "idl_class",
    "message",
    "ros_time",
    "stamp_seconds",
    "to_wire",
    "topic_name",
]

_ACKERMANN = {
    "ackermann_msgs/msg/AckermannDrive": (
        "float32 steering_angle\nfloat32 steering_angle_velocity\nfloat32 speed\n"
        "float32 acceleration\nfloat32 jerk\n"
    ),
    "ackermann_msgs/msg/AckermannDriveStamped": (
        "std_msgs/Header header\nackermann_msgs/AckermannDrive drive\n"
    ),
}


def _typestore():
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    for name, text in _ACKERMANN.items():
        store.register(get_types_from_msg(text, name))
    return store


TYPESTORE = _typestore()
"""The rosbags type store every message of adverbnav's bus comes from."""

_NAME = re.compile(r"^~?/?[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*$")


def topic_name(name: str, namespace: str = "") -> str:
    """The DDS topic of ROS 2 topic ``name``: ``rt/`` + the absolute name without its slash.

    A ROS name starts with a letter and holds letters, digits, ``_`` and ``/`` separators; a
    relative name is put under ``namespace``.
    """
    if not _NAME.match(name) or "__" in name or name.endswith("_"):
        raise ConfigError(
            f"Topic '{name}' is not a valid ROS 2 name; use letters, digits, '_' and '/', "
            "starting with a letter (for example /camera/image_raw)."
        )
    if not name.startswith("/"):
        ns = namespace.strip("/")
        name = f"/{ns}/{name}" if ns else f"/{name}"
    return "rt" + name


def dds_type_name(msgtype: str) -> str:
    """ROS 2's DDS name of a message type: ``pkg/msg/Name`` -> ``pkg::msg::dds_::Name_``."""
    pkg, kind, name = msgtype.split("/")
    return f"{pkg}::{kind}::dds_::{name}_"


def message(msgtype: str, **fields: Any) -> Any:
    """A ROS 2 message object (a rosbags dataclass) of ``msgtype`` with ``fields``."""
    return TYPESTORE.types[msgtype](**fields)


def ros_time(t: float) -> Any:
    """``builtin_interfaces/msg/Time`` for ``t`` seconds."""
    ns = int(round(t * 1e9))
    return message(
        "builtin_interfaces/msg/Time", sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000
    )


def stamp_seconds(stamp: Any) -> float:
    """Seconds of a ``builtin_interfaces/msg/Time``."""
    return stamp.sec + stamp.nanosec * 1e-9


_BASE = {
    "bool": ("bool", np.bool_),
    "byte": ("uint8", np.uint8),
    "char": ("uint8", np.uint8),
    "int8": ("int8", np.int8),
    "uint8": ("uint8", np.uint8),
    "int16": ("int16", np.int16),
    "uint16": ("uint16", np.uint16),
    "int32": ("int32", np.int32),
    "uint32": ("uint32", np.uint32),
    "int64": ("int64", np.int64),
    "uint64": ("uint64", np.uint64),
    "float32": ("float32", np.float32),
    "float64": ("float64", np.float64),
}
_BYTES = ("uint8", "int8", "byte", "char")


def _idl_base(name: str) -> Any:
    from cyclonedds.idl import types

    if name == "string":
        return str
    if name == "bool":
        return bool
    return getattr(types, _BASE[name][0])


def _idl_field(node: tuple) -> Any:
    from cyclonedds.idl import types

    kind, spec = node
    kind = int(kind)
    if kind == 1:  # base
        return _idl_base(spec[0])
    if kind == 2:  # nested message
        return idl_class(spec)
    inner, length = spec
    element = _idl_field(inner)
    if kind == 3:
        return types.array[element, length]
    return types.sequence[element]


@cache
def idl_class(msgtype: str) -> type:
    """The ``cyclonedds`` IdlStruct of ``msgtype``, named as ROS 2 names it on DDS."""
    from cyclonedds.idl import make_idl_struct

    _, fields = TYPESTORE.fielddefs[msgtype]
    layout = {name: _idl_field(node) for name, node in fields}
    if not layout:  # ROS 2's IDL gives an empty message one placeholder byte
        from cyclonedds.idl import types

        layout = {"structure_needs_at_least_one_member": types.uint8}
    cls = make_idl_struct(msgtype.split("/")[-1] + "_", dds_type_name(msgtype), layout)
    _fast_byte_sequences(cls, [name for name, node in fields if _is_byte_sequence(node)])
    return cls


def _is_byte_sequence(node: tuple) -> bool:
    kind, spec = int(node[0]), node[1]
    return kind == 4 and int(spec[0][0]) == 1 and spec[0][1][0] in _BYTES


def _fast_byte_sequences(cls: type, names: list[str]) -> None:
    """Let ``uint8[]``/``int8[]`` members be copied as one ``bytes`` block.

    The type (and its XTypes description) stays ``sequence<uint8>``; only the Python codec
    of the member is swapped for Cyclone's own ``bytes`` codec, whose wire layout (a uint32
    length, then the raw bytes) is the same. A library without that layout keeps its
    element-by-element codec, which is correct and slower.
    """
    if not names:
        return
    from cyclonedds.idl._machinery import BytesMachine, StructMachine

    cls.__idl__.populate()
    machine = cls.__idl__.v1_machine
    if isinstance(machine, StructMachine):
        for name in names:
            machine.members_machines[name] = BytesMachine()


def to_wire(msg: Any) -> Any:
    """The IdlStruct sample of a rosbags message (recursively)."""
    msgtype = msg.__msgtype__
    _, fields = TYPESTORE.fielddefs[msgtype]
    values = {name: _value_to_wire(node, getattr(msg, name)) for name, node in fields}
    if not values:
        values = {"structure_needs_at_least_one_member": 0}
    return idl_class(msgtype)(**values)


def _value_to_wire(node: tuple, value: Any) -> Any:
    kind, spec = int(node[0]), node[1]
    if kind == 1:
        if spec[0] in ("string", "bool"):
            return value
        return float(value) if spec[0].startswith("float") else int(value)
    if kind == 2:
        return to_wire(value)
    inner = spec[0]
    if int(inner[0]) == 1:
        if kind == 4 and inner[1][0] in _BYTES:
            return np.ascontiguousarray(value, dtype=_BASE[inner[1][0]][1]).tobytes()
        if inner[1][0] == "string":
            return list(value)
        return np.asarray(value).tolist()
    return [_value_to_wire(inner, v) for v in value]


def from_wire(sample: Any, msgtype: str) -> Any:
    """The rosbags message of an IdlStruct sample received for ``msgtype``."""
    _, fields = TYPESTORE.fielddefs[msgtype]
    values = {name: _value_from_wire(node, getattr(sample, name)) for name, node in fields}
    return TYPESTORE.types[msgtype](**values)


def _value_from_wire(node: tuple, value: Any) -> Any:
    kind, spec = int(node[0]), node[1]
    if kind == 1:
        return value
    if kind == 2:
        return from_wire(value, spec)
    inner = spec[0]
    if int(inner[0]) == 1:
        name = inner[1][0]
        if name == "string":
            return list(value)
        if isinstance(value, bytes | bytearray):
            return np.frombuffer(value, dtype=_BASE[name][1]).copy()
        return np.asarray(value, dtype=_BASE[name][1])
    return [_value_from_wire(inner, v) for v in value]
