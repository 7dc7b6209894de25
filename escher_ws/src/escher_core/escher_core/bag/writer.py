"""Writing ROS 2 MCAP bags (rosbag2 format version 9) with rosbags.

A bag is a rosbag2 directory `PATH/` holding `PATH/<name>.mcap` and `metadata.yaml`: MCAP
profile ros2, ros2msg schemas, cdr messages, per-channel `offered_qos_profiles`, plus the
`rosbag2` metadata record, which is what rosbag2 (`ros2 bag play`) and Foxglove open.
Timestamps are log times in ns (the recorder's ROS clock at receipt).
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from rosbags.interfaces import Connection, Qos
from rosbags.rosbag2 import StoragePlugin, Writer, WriterError

from escher_core.bag import crc
from escher_core.bag.errors import BagError
from escher_core.bag.typestore import escher_typestore, normalize_msgtype


class BagWriter:
    """Write messages to a new bag directory; use as a context manager or call close()."""

    def __init__(self, path: str | Path, typestore=None) -> None:
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f"bag {self.path}: already exists; choose a new path (bags are never "
                           "overwritten)")
        if not self.path.parent.is_dir():
            raise BagError(f"bag {self.path}: parent folder {self.path.parent} does not exist")
        self.typestore = typestore or escher_typestore()
        self._writer = Writer(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._connections: dict[str, Connection] = {}
        self.counts: dict[str, int] = {}
        try:
            self._writer.open()
        except (WriterError, OSError) as err:
            raise BagError(f"bag {self.path}: cannot create it: {err}") from None
        self._open = True

    @property
    def mcap_path(self) -> Path:
        """The .mcap file inside the bag directory."""
        return self.path / f"{self.path.name}.mcap"

    def add_topic(self, topic: str, msgtype: str, offered_qos: Sequence[Qos] = ()) -> None:
        """Declare a topic with its type ('pkg/msg/Type') and the publishers' offered QoS."""
        self._check_open()
        if topic in self._connections:
            raise BagError(f"bag {self.path}: topic {topic} was already added")
        msgtype = normalize_msgtype(msgtype)
        if msgtype not in self.typestore.fielddefs:
            raise BagError(f"bag {self.path}: message type {msgtype} of topic {topic} is not in "
                           "the type store (ROS 2 Jazzy + escher_interfaces)")
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=self.typestore, offered_qos_profiles=list(offered_qos))
        self.counts[topic] = 0

    def has_topic(self, topic: str) -> bool:
        return topic in self._connections

    def write_cdr(self, topic: str, log_time_ns: int, data: bytes | memoryview) -> None:
        """Append one already CDR-serialized message (bytes as received from DDS)."""
        self._check_open()
        conn = self._connections.get(topic)
        if conn is None:
            raise BagError(f"bag {self.path}: topic {topic} was not added before writing")
        if log_time_ns < 0:
            raise BagError(f"bag {self.path}: negative log time {log_time_ns} ns on {topic}")
        self._writer.write(conn, int(log_time_ns), data)
        self.counts[topic] += 1

    def write(self, topic: str, log_time_ns: int, message: object) -> None:
        """Serialize a rosbags message object to CDR and append it."""
        conn = self._connections.get(topic)
        if conn is None:
            raise BagError(f"bag {self.path}: topic {topic} was not added before writing")
        self.write_cdr(topic, log_time_ns, self.typestore.serialize_cdr(message, conn.msgtype))

    def set_custom_data(self, key: str, value: str) -> None:
        """A string stored in metadata.yaml's custom_data and the rosbag2 metadata record."""
        self._check_open()
        if not isinstance(value, str):
            raise BagError(f"bag {self.path}: custom data {key!r} must be a string")
        self._writer.set_custom_data(key, value)

    def close(self) -> None:
        """Write index, summary and metadata.yaml, then the CRCs (crc.seal); idempotent."""
        if not self._open:
            return
        self._open = False
        try:
            self._writer.close()
            crc.seal(self.mcap_path)
        except (WriterError, OSError, ValueError) as err:
            raise BagError(f"bag {self.path}: could not be closed cleanly: {err}") from None

    def _check_open(self) -> None:
        if not self._open:
            raise BagError(f"bag {self.path}: already closed")

    def __enter__(self) -> "BagWriter":
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False
