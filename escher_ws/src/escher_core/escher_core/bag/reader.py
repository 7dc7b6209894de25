"""Reading ROS 2 MCAP bags: messages in log-time order, and a summary (`info`).

Accepts a rosbag2 directory holding one `.mcap` file, or a `.mcap` file, read with the mcap
library (mcap_file: integrity checked at open, CRCs by the library). Every failure (missing,
truncated, corrupted, not a ROS 2 bag, undecodable message) raises BagError naming the file and
the problem. `recover=True` reads a truncated file (a recorder killed before close) from its
complete chunks instead of refusing it; `BagInfo.truncation` then says how much it holds.
"""
from __future__ import annotations

import fnmatch
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from rosbags.interfaces import Qos
from rosbags.serde import SerdeError

from escher_core.bag import cdr, ros2_profile
from escher_core.bag.errors import BagError
from escher_core.bag.legacy import Upgrader
from escher_core.bag.mcap_file import READ_ERRORS, McapFile, Truncation
from escher_core.bag.typestore import escher_typestore, is_base_type, types_from_schema


def find_mcap(path: str | Path) -> Path:
    """The .mcap file of a bag given as a rosbag2 directory or as the file itself."""
    path = Path(path)
    if not path.exists():
        raise BagError(f"bag {path}: does not exist")
    if path.is_file():
        if path.suffix != ".mcap":
            raise BagError(f"bag {path}: not a .mcap file (give a .mcap file or a rosbag2 "
                           "directory holding one)")
        return path
    files = sorted(path.glob("*.mcap"))
    if not files:
        raise BagError(f"bag {path}: the directory holds no .mcap file")
    if len(files) > 1:
        raise BagError(f"bag {path}: the directory holds {len(files)} .mcap files; split bags "
                       "are not supported")
    return files[0]


@dataclass(frozen=True)
class TopicInfo:
    """One recorded topic: name, type ('pkg/msg/Type'), message count, publishers' QoS."""
    name: str
    msgtype: str
    count: int
    offered_qos: tuple[Qos, ...] = ()


@dataclass(frozen=True)
class BagInfo:
    """Summary of a bag; times are log times in ns."""
    path: Path
    topics: dict[str, TopicInfo] = field(default_factory=dict)
    message_count: int = 0
    start_ns: int = 0
    end_ns: int = 0
    truncation: Truncation | None = None  # a file cut short, read from its complete chunks

    @property
    def duration(self) -> float:
        """s between the first and the last message."""
        return (self.end_ns - self.start_ns) * 1e-9 if self.message_count else 0.0

    def as_dict(self) -> dict:
        return {
            "path": str(self.path),
            "message_count": self.message_count,
            "start_ns": self.start_ns,
            "end_ns": self.end_ns,
            "duration_s": self.duration,
            "topics": {t.name: {"type": t.msgtype, "count": t.count}
                       for t in self.topics.values()},
            "truncated": self.truncation.as_dict() if self.truncation else None,
        }


@dataclass(frozen=True)
class _Topic:
    """A recorded topic: its MCAP channel and what the summary says of it."""
    name: str
    msgtype: str
    channel_id: int
    count: int
    offered_qos: tuple[Qos, ...]


class BagReader:
    """An open bag; use as a context manager or call close(). recover=True: a truncated file is
    read from its complete chunks (see `truncation`) instead of raising BagError."""

    def __init__(self, path: str | Path, recover: bool = False) -> None:
        self.path = find_mcap(path)
        self._mcap = McapFile(self.path, recover)
        try:
            self._load()
        except BaseException:
            self._mcap.close()
            raise

    @property
    def truncation(self) -> Truncation | None:
        """What a truncated file still holds (None: the file is complete)."""
        return self._mcap.truncation

    def _load(self) -> None:
        if self._mcap.header.profile != ros2_profile.PROFILE:
            raise BagError(f"bag {self.path}: not a ROS 2 bag (the MCAP profile is "
                           f"{self._mcap.header.profile!r}, not 'ros2')")
        summary = self._mcap.summary
        counts = summary.statistics.channel_message_counts
        self._by_topic: dict[str, _Topic] = {}
        bag_types: dict = {}
        for channel in summary.channels.values():
            if channel.topic in self._by_topic:
                raise BagError(f"bag {self.path}: topic {channel.topic} has more than one channel "
                               "(several types?); not supported")
            schema = summary.schemas.get(channel.schema_id)
            if schema is None or channel.message_encoding != ros2_profile.MESSAGE_ENCODING:
                raise BagError(f"bag {self.path}: topic {channel.topic} is not a ROS 2 channel "
                               f"(encoding {channel.message_encoding!r}, schema "
                               f"{'none' if schema is None else repr(schema.encoding)})")
            try:
                offered = ros2_profile.offered_qos(channel.metadata)
            except Exception as err:  # YAML that rosbags cannot parse
                raise BagError(f"bag {self.path}: corrupted: the offered QoS of {channel.topic} "
                               f"cannot be parsed: {err}") from None
            self._by_topic[channel.topic] = _Topic(channel.topic, schema.name, channel.id,
                                                   counts.get(channel.id, 0), offered)
            if not is_base_type(schema.name) and schema.data:
                try:  # the bag's own definition of a non-standard type is the truth
                    bag_types.update(types_from_schema(schema.name, schema.data.decode()))
                except Exception as err:  # a schema text that rosbags cannot parse
                    raise BagError(f"bag {self.path}: the schema of {schema.name} (topic "
                                   f"{channel.topic}) cannot be parsed: {err}") from None
        self.typestore = escher_typestore(bag_types)
        self.upgrader = Upgrader(self.typestore, escher_typestore())   # older wires read as today's
        missing = sorted({c.msgtype for c in self._by_topic.values()} - set(self.typestore.fielddefs))
        if missing:
            raise BagError(f"bag {self.path}: no definition of {', '.join(missing)} (no schema "
                           "in the bag, not a ROS 2 Jazzy or escher_interfaces type)")

    def info(self) -> BagInfo:
        """Topics, types, counts and time range, from the file's summary section (or, for a
        truncated file, from its complete chunks)."""
        stats = self._mcap.summary.statistics
        topics = {t.name: TopicInfo(t.name, t.msgtype, t.count, t.offered_qos)
                  for t in sorted(self._by_topic.values(), key=lambda t: t.name)}
        count = stats.message_count
        return BagInfo(self.path, topics, count, stats.message_start_time if count else 0,
                       stats.message_end_time if count else 0, self.truncation)

    def topic_info(self, topic: str) -> TopicInfo:
        return self.info().topics[self._select([topic])[0].name]

    def verify(self) -> BagInfo:
        """Check the whole file: the record framing, and that the messages
        read agree with the summary (counts per topic, first and last log time); returns info()
        or raises BagError."""
        info = self.info()
        seen = {t: 0 for t in info.topics}
        first, last = None, None
        for topic, stamp, _ in self.messages(raw=True):
            seen[topic] += 1
            first = stamp if first is None else min(first, stamp)
            last = stamp if last is None else max(last, stamp)
        for name, topic in info.topics.items():
            if seen[name] != topic.count:
                raise BagError(f"bag {self.path}: corrupted: topic {name} has {seen[name]} "
                               f"messages but the summary says {topic.count}")
        if first is not None and (first, last) != (info.start_ns, info.end_ns):
            raise BagError(f"bag {self.path}: corrupted: messages span {first}..{last} ns but "
                           f"the summary says {info.start_ns}..{info.end_ns} ns")
        return info

    def topics_matching(self, patterns: Iterable[str] | None) -> list[str]:
        """Recorded topic names matching names or fnmatch patterns (None = all); BagError when a
        pattern matches nothing."""
        return [t.name for t in self._select(patterns)]

    def messages_present(self, topics: Iterable[str]) -> Iterator[tuple[str, int, object]]:
        """messages() of those of `topics` (exact names) the bag has; none if it has none of them.
        The offline estimator's `open_messages` (escher_core.friction.offline)."""
        present = [t for t in topics if t in self._by_topic]
        return self.messages(present) if present else iter(())

    def _select(self, topics: Iterable[str] | None) -> list[_Topic]:
        if topics is None:
            return list(self._by_topic.values())
        chosen: list[_Topic] = []
        for want in topics:
            hits = [c for name, c in self._by_topic.items() if fnmatch.fnmatchcase(name, want)]
            if not hits:
                raise BagError(f"bag {self.path}: no topic {want!r}; it has: "
                               + ", ".join(sorted(self._by_topic)))
            chosen += [c for c in hits if c not in chosen]
        return chosen

    def messages(self, topics: Iterable[str] | None = None, start_ns: int | None = None,
                 stop_ns: int | None = None, raw: bool = False
                 ) -> Iterator[tuple[str, int, object]]:
        """(topic, log time ns, message) in log-time order.

        topics: names or fnmatch patterns (None = all); start_ns <= t < stop_ns;
        raw=True yields the CDR bytes instead of a deserialized rosbags message object. Messages
        of an older wire come as today's (escher_core.bag.legacy), deserialized or as bytes.
        """
        chosen = self._select(topics)
        if not chosen:
            return
        types = {t.name: t.msgtype for t in chosen}
        gen = self._mcap.reader.iter_messages(topics=set(types), starting_at=start_ns,
                                              ending_before=stop_ns, log_time_order=True)
        index = 0
        while True:
            try:
                _, channel, message = next(gen)
            except StopIteration:
                return
            except READ_ERRORS as err:
                raise BagError(f"bag {self.path}: corrupted: {type(err).__name__}: {err}") from None
            topic, stamp = channel.topic, message.log_time
            if raw:
                try:
                    yield topic, stamp, self.upgrader.cdr(types[topic], message.data)
                except (SerdeError, *READ_ERRORS) as err:
                    raise BagError(f"bag {self.path}: message {index} (topic {topic}, t = {stamp} ns) "
                                   f"cannot be read as today's {types[topic]}: {err}") from None
            else:
                try:
                    msg = self.upgrader.message(
                        types[topic], cdr.deserialize(self.typestore, message.data, types[topic]))
                except (SerdeError, *READ_ERRORS) as err:
                    raise BagError(f"bag {self.path}: corrupted: message {index} (topic "
                                   f"{topic}, t = {stamp} ns) cannot be decoded as "
                                   f"{types[topic]}: {err}") from None
                yield topic, stamp, msg
            index += 1

    def close(self) -> None:
        self._mcap.close()

    def __enter__(self) -> "BagReader":
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False


def bag_info(path: str | Path, verify: bool = False, recover: bool = False) -> BagInfo:
    """Summary of the bag at path (verify=True also reads every message; recover=True reads a
    truncated file's complete chunks)."""
    with BagReader(path, recover) as reader:
        return reader.verify() if verify else reader.info()


def read_messages(path: str | Path, topics: Iterable[str] | None = None,
                  raw: bool = False) -> Iterator[tuple[str, int, object]]:
    """(topic, log time ns, message) of the bag at path, in log-time order."""
    with BagReader(path) as reader:
        yield from reader.messages(topics, raw=raw)
