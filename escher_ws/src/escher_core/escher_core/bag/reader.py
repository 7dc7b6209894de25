"""Reading ROS 2 MCAP bags: messages in log-time order, and a summary (`info`).

Accepts a rosbag2 directory holding one `.mcap` file, or a `.mcap` file. Opening checks the
file's CRCs (crc.check) and its structure; every failure (missing,
truncated, corrupted, not a ROS 2 bag, undecodable message) raises BagError naming the file and
the problem.
"""
from __future__ import annotations

import fnmatch
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from rosbags.interfaces import Connection, Qos
from rosbags.rosbag2 import ReaderError
from rosbags.rosbag2.storage_mcap import McapReader
from rosbags.serde import SerdeError

from escher_core.bag import crc
from escher_core.bag.legacy import Upgrader
from escher_core.bag.errors import BagError
from escher_core.bag.typestore import escher_typestore, is_base_type, types_from_schema

# rosbags' wording -> what it means for the user
_EXPLANATIONS = (
    ("seems to be empty", "the file is empty (0 bytes)"),
    ("File magic is invalid", "not an MCAP file (bad magic bytes at the start)"),
    ("File end magic is invalid",
     "truncated or not closed cleanly: the MCAP footer is missing at the end of the file "
     "(recording killed before close, or the file was cut)"),
    ("Invalid MCAP footer", "truncated or corrupted: the MCAP footer record is invalid"),
    ("Invalid MCAP summary offset", "corrupted: the footer points outside the file"),
    ("Truncated record", "truncated or corrupted: a record runs past the end of the file"),
    ("Chunk checksum mismatch",
     "corrupted: a chunk's CRC-32 does not match its bytes (data changed after writing)"),
    ("Chunk size mismatch", "corrupted: a chunk's size does not match its header"),
    ("Profile is not ros2", "not a ROS 2 bag (the MCAP profile is not 'ros2')"),
    ("Invalid message record length", "corrupted: a message record has an impossible length"),
    ("Invalid chunk record length", "corrupted: a chunk record has an impossible length"),
    ("Compressed data exceeds", "corrupted: chunk data runs past its record"),
)


def _explain(path: Path, err: BaseException) -> BagError:
    text = str(err)
    for key, meaning in _EXPLANATIONS:
        if key in text:
            return BagError(f"bag {path}: {meaning} [{text}]")
    return BagError(f"bag {path}: cannot be read: {type(err).__name__}: {text}")


# what a damaged file can make rosbags' MCAP reader raise besides ReaderError
_READ_ERRORS = (ReaderError, OSError, EOFError, ValueError, KeyError, IndexError, TypeError,
                AssertionError, UnicodeDecodeError, OverflowError, MemoryError)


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
        }


class BagReader:
    """An open bag; use as a context manager or call close()."""

    def __init__(self, path: str | Path) -> None:
        self.path = find_mcap(path)
        self._mcap = McapReader(self.path)
        try:
            self._mcap.open()
        except _READ_ERRORS as err:
            raise _explain(self.path, err) from None
        problems = crc.check(self.path)  # changed bytes anywhere, incl. summary and indexes
        if problems:
            self._mcap.close()
            raise BagError(f"bag {self.path}: corrupted: " + "; ".join(problems))
        self._by_topic: dict[str, Connection] = {}
        bag_types: dict = {}
        for conn in self._mcap.connections:
            if conn.topic in self._by_topic:
                raise BagError(f"bag {self.path}: topic {conn.topic} has more than one channel "
                               "(several types?); not supported")
            self._by_topic[conn.topic] = conn
            if not is_base_type(conn.msgtype) and conn.msgdef.data:
                try:  # the bag's own definition of a non-standard type is the truth
                    bag_types.update(types_from_schema(conn.msgtype, conn.msgdef.data))
                except Exception as err:  # a schema text that rosbags cannot parse
                    raise BagError(f"bag {self.path}: the schema of {conn.msgtype} (topic "
                                   f"{conn.topic}) cannot be parsed: {err}") from None
        self.typestore = escher_typestore(bag_types)
        self.upgrader = Upgrader(self.typestore, escher_typestore())   # older wires read as today's
        missing = sorted({c.msgtype for c in self._by_topic.values()} - set(self.typestore.fielddefs))
        if missing:
            raise BagError(f"bag {self.path}: no definition of {', '.join(missing)} (no schema "
                           "in the bag, not a ROS 2 Jazzy or escher_interfaces type)")

    def info(self) -> BagInfo:
        """Topics, types, counts and time range, from the file's summary section."""
        meta = self._mcap.metadata
        topics = {
            c.topic: TopicInfo(c.topic, c.msgtype, c.msgcount,
                               tuple(getattr(c.ext, "offered_qos_profiles", ())))
            for c in sorted(self._by_topic.values(), key=lambda c: c.topic)
        }
        count = meta.message_count
        return BagInfo(self.path, topics, count,
                       meta.start_time if count else 0,
                       meta.end_time - 1 if count else 0)  # rosbags' end_time is last + 1

    def topic_info(self, topic: str) -> TopicInfo:
        return self.info().topics[self._select([topic])[0].topic]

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
        return [c.topic for c in self._select(patterns)]

    def messages_present(self, topics: Iterable[str]) -> Iterator[tuple[str, int, object]]:
        """messages() of those of `topics` (exact names) the bag has; none if it has none of them.
        The offline estimator's `open_messages` (escher_core.friction.offline)."""
        present = [t for t in topics if t in self._by_topic]
        return self.messages(present) if present else iter(())

    def _select(self, topics: Iterable[str] | None) -> list[Connection]:
        if topics is None:
            return list(self._by_topic.values())
        chosen: list[Connection] = []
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
        conns = self._select(topics)
        if not conns:
            return
        gen = self._mcap.messages(conns, start_ns, stop_ns)
        index = 0
        while True:
            try:
                conn, stamp, data = next(gen)
            except StopIteration:
                return
            except _READ_ERRORS as err:
                raise _explain(self.path, err) from None
            if raw:
                try:
                    yield conn.topic, stamp, self.upgrader.cdr(conn.msgtype, data)
                except (SerdeError, *_READ_ERRORS) as err:
                    raise BagError(f"bag {self.path}: message {index} (topic {conn.topic}, t = {stamp} ns) "
                                   f"cannot be read as today's {conn.msgtype}: {err}") from None
            else:
                try:
                    msg = self.upgrader.message(conn.msgtype, self.typestore.deserialize_cdr(data, conn.msgtype))
                except (SerdeError, *_READ_ERRORS) as err:
                    raise BagError(f"bag {self.path}: corrupted: message {index} (topic "
                                   f"{conn.topic}, t = {stamp} ns) cannot be decoded as "
                                   f"{conn.msgtype}: {err}") from None
                yield conn.topic, stamp, msg
            index += 1

    def close(self) -> None:
        try:
            self._mcap.close()
        except Exception:  # closing a damaged file must not hide the first error
            pass

    def __enter__(self) -> "BagReader":
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False


def bag_info(path: str | Path, verify: bool = False) -> BagInfo:
    """Summary of the bag at path (verify=True also reads every message)."""
    with BagReader(path) as reader:
        return reader.verify() if verify else reader.info()


def read_messages(path: str | Path, topics: Iterable[str] | None = None,
                  raw: bool = False) -> Iterator[tuple[str, int, object]]:
    """(topic, log time ns, message) of the bag at path, in log-time order."""
    with BagReader(path) as reader:
        yield from reader.messages(topics, raw=raw)
