"""What makes an MCAP file a rosbag2 bag, beyond the MCAP records (mcap library) themselves.

- the `ros2` profile: schema encoding `ros2msg` (the type's `.msg` text followed by its
  dependencies), message encoding `cdr`, and per channel the publishers' QoS as YAML in the
  metadata key `offered_qos_profiles`;
- the `rosbag2` metadata record (`serialized_metadata`) and the `metadata.yaml` next to the file,
  both the rosbag2 format version 9 `rosbag2_bagfile_information`, written at close.
QoS YAML is rosbags' own v9 form (`dump_qos_v9` / `parse_qos`), so rosbag2, rosbags and this
package read each other's bags.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import yaml
from rosbags.interfaces import Qos
from rosbags.rosbag2.metadata import dump_qos_v9, parse_qos

PROFILE = "ros2"
MESSAGE_ENCODING = "cdr"
QOS_KEY = "offered_qos_profiles"
METADATA_RECORD = "rosbag2"
METADATA_KEY = "serialized_metadata"
BAG_VERSION = 9
_IDL_MARK = "=" * 80 + "\nIDL: "


def schema_of(typestore, msgtype: str) -> tuple[str, bytes]:
    """(schema encoding, schema data) of a type: its definition text with its dependencies."""
    text, _ = typestore.generate_msgdef(msgtype, ros_version=2)
    return ("ros2idl" if text.startswith(_IDL_MARK) else "ros2msg"), text.encode()


def channel_metadata(offered: Sequence[Qos]) -> dict[str, str]:
    """The channel metadata of a topic recorded from publishers offering these QoS profiles."""
    return {QOS_KEY: _dump(dump_qos_v9(list(offered)))}


def offered_qos(metadata: Mapping[str, str]) -> tuple[Qos, ...]:
    """The publishers' QoS profiles stored in a channel's metadata (none if absent)."""
    return tuple(parse_qos(metadata.get(QOS_KEY, "")))


@dataclass
class TopicRecord:
    """One recorded topic as rosbag2's metadata lists it."""
    name: str
    msgtype: str
    offered: Sequence[Qos]
    type_hash: str
    count: int = 0


def bagfile_information(file_name: str, topics: Sequence[TopicRecord], start_ns: int,
                        end_ns: int, custom_data: Mapping[str, str]) -> dict:
    """rosbag2's `rosbag2_bagfile_information` (format version 9) of a single-file bag; times in
    ns, end_ns the last message's log time."""
    count = sum(t.count for t in topics)
    start = start_ns if count else 0
    duration = {"nanoseconds": max(0, end_ns - start_ns) if count else 0}
    return {
        "version": BAG_VERSION,
        "storage_identifier": "mcap",
        "relative_file_paths": [file_name],
        "duration": duration,
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": count,
        "topics_with_message_count": [
            {"topic_metadata": {"name": t.name, "type": t.msgtype,
                                "serialization_format": MESSAGE_ENCODING,
                                "offered_qos_profiles": dump_qos_v9(list(t.offered)),
                                "type_description_hash": t.type_hash},
             "message_count": t.count}
            for t in topics],
        "compression_format": "",
        "compression_mode": "",
        "files": [{"path": file_name, "starting_time": {"nanoseconds_since_epoch": start},
                   "duration": duration, "message_count": count}],
        "custom_data": dict(custom_data) or None,
        "ros_distro": "jazzy",
    }


def metadata_record(info: dict) -> dict[str, str]:
    """The `rosbag2` metadata record's key-value map."""
    return {METADATA_KEY: _dump(info)}


def metadata_yaml(info: dict) -> str:
    """The text of `metadata.yaml`."""
    return _dump({"rosbag2_bagfile_information": info}) + "\n"


def _dump(data) -> str:
    return yaml.safe_dump(data, default_flow_style=False, sort_keys=False).strip()
