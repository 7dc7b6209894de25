"""Writing ROS 2 MCAP bags (rosbag2 format version 9), streamed with the mcap library.

A bag is a rosbag2 directory `PATH/` holding `PATH/<name>.mcap` and, once closed,
`metadata.yaml`: MCAP profile ros2, ros2msg schemas, cdr messages, per-channel
`offered_qos_profiles`, plus the `rosbag2` metadata record (ros2_profile), which is what rosbag2
(`ros2 bag play`) and Foxglove open. Timestamps are log times in ns.

Durable: messages go into chunks (uncompressed, as rosbag2 writes them by default) that the
mcap Writer writes to the file as they fill (chunk_size bytes), and at least every flush_period s
of wall time a partly filled chunk is ended and flushed to the OS, so memory stays bounded (one
chunk, plus an index entry of about 100 bytes per chunk) however long the recording, and a writer
killed without close (SIGKILL) leaves every chunk but the last flush_period s readable (reader:
BagReader(path, recover=True)). The mcap library computes the CRCs (chunk, data section,
summary); close() writes the summary from memory and never reads the file back.
"""
from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path

from mcap.writer import CompressionType, Writer
from rosbags.interfaces import Qos

from escher_core.bag import ros2_profile
from escher_core.bag.errors import BagError
from escher_core.bag.typestore import escher_typestore, normalize_msgtype

CHUNK_SIZE = 1024 * 1024   # bytes of uncompressed records per chunk
FLUSH_PERIOD = 1.0         # s of wall time at most between a message and its chunk on disk


class BagWriter:
    """Write messages to a new bag directory; use as a context manager or call close()."""

    def __init__(self, path: str | Path, typestore=None, chunk_size: int = CHUNK_SIZE,
                 flush_period: float = FLUSH_PERIOD) -> None:
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f"bag {self.path}: already exists; choose a new path (bags are never "
                           "overwritten)")
        if not self.path.parent.is_dir():
            raise BagError(f"bag {self.path}: parent folder {self.path.parent} does not exist")
        if chunk_size < 1 or not flush_period > 0.0:
            raise BagError(f"bag {self.path}: chunk_size must be >= 1 byte and flush_period > 0 s "
                           f"(got {chunk_size}, {flush_period})")
        self.typestore = typestore or escher_typestore()
        self.flush_period = flush_period
        try:
            self.path.mkdir()
            self._file = open(self.mcap_path, "xb")
        except OSError as err:
            raise BagError(f"bag {self.path}: cannot create it: {err}") from None
        self._mcap = Writer(self._file, chunk_size=chunk_size, compression=CompressionType.NONE,
                            enable_crcs=True, enable_data_crcs=True)
        self._mcap.start(profile=ros2_profile.PROFILE, library="escher BagWriter (mcap-python)")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._topics: dict[str, ros2_profile.TopicRecord] = {}
        self.custom_data: dict[str, str] = {}
        self.message_count, self.start_ns, self.end_ns = 0, 0, 0
        self._flushed = time.monotonic()
        self._open = True

    @property
    def mcap_path(self) -> Path:
        """The .mcap file inside the bag directory."""
        return self.path / f"{self.path.name}.mcap"

    @property
    def counts(self) -> dict[str, int]:
        """Messages written so far, per topic."""
        return {name: t.count for name, t in self._topics.items()}

    def add_topic(self, topic: str, msgtype: str, offered_qos: Sequence[Qos] = ()) -> None:
        """Declare a topic with its type ('pkg/msg/Type') and the publishers' offered QoS."""
        self._check_open()
        if topic in self._topics:
            raise BagError(f"bag {self.path}: topic {topic} was already added")
        msgtype = normalize_msgtype(msgtype)
        if msgtype not in self.typestore.fielddefs:
            raise BagError(f"bag {self.path}: message type {msgtype} of topic {topic} is not in "
                           "the type store (ROS 2 Jazzy + escher_interfaces)")
        if msgtype not in self._schemas:
            encoding, data = ros2_profile.schema_of(self.typestore, msgtype)
            self._schemas[msgtype] = self._mcap.register_schema(msgtype, encoding, data)
        self._channels[topic] = self._mcap.register_channel(
            topic, ros2_profile.MESSAGE_ENCODING, self._schemas[msgtype],
            ros2_profile.channel_metadata(offered_qos))
        self._topics[topic] = ros2_profile.TopicRecord(topic, msgtype, list(offered_qos),
                                                       self.typestore.hash_rihs01(msgtype))

    def has_topic(self, topic: str) -> bool:
        return topic in self._topics

    def write_cdr(self, topic: str, log_time_ns: int, data: bytes | memoryview) -> None:
        """Append one already CDR-serialized message (bytes as received from DDS)."""
        self._check_open()
        record = self._topics.get(topic)
        if record is None:
            raise BagError(f"bag {self.path}: topic {topic} was not added before writing")
        if log_time_ns < 0:
            raise BagError(f"bag {self.path}: negative log time {log_time_ns} ns on {topic}")
        t = int(log_time_ns)
        self._mcap.add_message(self._channels[topic], t, data, t)
        if self.message_count == 0:
            self.start_ns = self.end_ns = t
        else:
            self.start_ns, self.end_ns = min(self.start_ns, t), max(self.end_ns, t)
        record.count += 1
        self.message_count += 1
        self.flush_if_due()

    def write(self, topic: str, log_time_ns: int, message: object) -> None:
        """Serialize a rosbags message object to CDR and append it."""
        record = self._topics.get(topic)
        if record is None:
            raise BagError(f"bag {self.path}: topic {topic} was not added before writing")
        self.write_cdr(topic, log_time_ns, self.typestore.serialize_cdr(message, record.msgtype))

    def flush_if_due(self) -> None:
        """flush() when the last one is flush_period s of wall time ago."""
        if self._open and time.monotonic() - self._flushed >= self.flush_period:
            self.flush()

    def flush(self) -> None:
        """End the chunk in progress and hand everything written so far to the OS (it survives
        the process being killed; not an fsync)."""
        self._check_open()
        try:
            self._mcap.flush()
        except OSError as err:
            raise BagError(f"bag {self.path}: cannot write: {err}") from None
        self._flushed = time.monotonic()

    def set_custom_data(self, key: str, value: str) -> None:
        """A string stored in metadata.yaml's custom_data and the rosbag2 metadata record."""
        self._check_open()
        if not isinstance(value, str):
            raise BagError(f"bag {self.path}: custom data {key!r} must be a string")
        self.custom_data[key] = value

    def close(self) -> None:
        """Write the last chunk, the rosbag2 metadata record, the summary and footer, then
        metadata.yaml; idempotent."""
        if not self._open:
            return
        self._open = False
        info = ros2_profile.bagfile_information(self.mcap_path.name, list(self._topics.values()),
                                                self.start_ns, self.end_ns, self.custom_data)
        try:
            self._mcap.add_metadata(ros2_profile.METADATA_RECORD, ros2_profile.metadata_record(info))
            self._mcap.finish()
            self._file.close()
            tmp = self.path / "metadata.yaml.tmp"
            tmp.write_text(ros2_profile.metadata_yaml(info), "utf8")
            tmp.replace(self.path / "metadata.yaml")
        except OSError as err:
            raise BagError(f"bag {self.path}: could not be closed cleanly: {err}") from None

    def _check_open(self) -> None:
        if not self._open:
            raise BagError(f"bag {self.path}: already closed")

    def __enter__(self) -> "BagWriter":
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False
