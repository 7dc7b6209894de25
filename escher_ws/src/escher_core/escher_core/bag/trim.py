"""Cut a recorded run down to what an offline re-estimation needs, as a zstd-compressed MCAP.

Keeps the chosen topics between two log times, with their schemas and channel metadata
(offered_qos_profiles), and writes a fresh rosbag2 metadata record (the trimmed bag's own message
counts, topics, start and duration; the source's custom data), so the result is still a ROS 2 bag
that rosbag2, Foxglove and `escher bag` open. Used to make the small sample in bags/. It never
overwrites: an output that exists (the input among them) is refused before anything is written.
"""
from __future__ import annotations

from collections import Counter
from pathlib import Path

import yaml

from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from escher_core import topics
from escher_core.bag import ros2_profile
from escher_core.bag.errors import BagError
from escher_core.bag.reader import find_mcap
from escher_core.model import names


def trim_bag(source: str | Path, output: str | Path, topics: list[str], start_ns: int, stop_ns: int,
             latched: tuple[str, ...] = (), latched_lead_ns: int = 500_000_000) -> dict:
    """Write the messages of `topics` with start_ns <= log time <= stop_ns to `output` (.mcap).

    For each topic in `latched` (state published on change, transient local), the last message
    before start_ns is kept too, logged `latched_lead_ns` ahead of start_ns, so the cut still says
    the state it began in, before its first sensor tick.

    Returns {"messages": n, "bytes": size of the output}. BagError, nothing written, if `output`
    exists (a file or folder, the input included) or is not an .mcap file name.
    """
    src = find_mcap(source)
    output = Path(output)
    if output.suffix != ".mcap":
        raise BagError(f"bag {src}: cannot trim to {output}: the output must be a new .mcap file name")
    if output.exists() or output.resolve() == src.resolve():
        raise BagError(f"bag {src}: cannot trim to {output}: it exists (trim never overwrites; "
                       "name a new .mcap file)")
    output.parent.mkdir(parents=True, exist_ok=True)
    counts: Counter = Counter()
    times: list[int] = []
    try:
        with open(src, "rb") as f_in, open(output, "xb") as f_out:
            reader = make_reader(f_in)
            header = reader.get_header()
            writer = Writer(f_out, compression=CompressionType.ZSTD, chunk_size=4 * 1024 * 1024)
            writer.start(profile=header.profile, library="escher bag trim")
            summary = reader.get_summary()
            schema_ids, channel_ids = {}, {}
            for channel in summary.channels.values():
                if channel.topic not in topics:
                    continue
                schema = summary.schemas[channel.schema_id]
                if schema.id not in schema_ids:
                    schema_ids[schema.id] = writer.register_schema(schema.name, schema.encoding, schema.data)
                channel_ids[channel.id] = writer.register_channel(
                    channel.topic, channel.message_encoding, schema_ids[schema.id], dict(channel.metadata))
            old_info = _bagfile_information(reader)
            for topic in latched:
                before = None
                for _, channel, message in reader.iter_messages(topics=[topic], ending_before=start_ns):
                    before = (channel, message)
                if before is not None:
                    channel, message = before
                    log_time = max(0, start_ns - latched_lead_ns)
                    writer.add_message(channel_ids[channel.id], log_time, message.data, message.publish_time,
                                       message.sequence)
                    counts[channel.topic] += 1
                    times.append(log_time)
            for _, channel, message in reader.iter_messages(topics=topics, starting_at=start_ns,
                                                              ending_at=stop_ns, log_time_order=True):
                writer.add_message(channel_ids[channel.id], message.log_time, message.data,
                                   message.publish_time, message.sequence)
                counts[channel.topic] += 1
                times.append(message.log_time)
            kept = [c for c in summary.channels.values() if c.id in channel_ids]
            info = _fresh_information(output.name, kept, summary.schemas, counts, times, old_info)
            writer.add_metadata(ros2_profile.METADATA_RECORD, ros2_profile.metadata_record(info))
            writer.finish()
    except (OSError, ValueError, KeyError) as err:
        raise BagError(f"bag {src}: cannot trim to {output}: {err}") from None
    return {"messages": sum(counts.values()), "bytes": output.stat().st_size}


def _bagfile_information(reader) -> dict:
    """The source's rosbag2_bagfile_information ({} if it has no rosbag2 metadata record)."""
    for record in reader.iter_metadata():
        if record.name == ros2_profile.METADATA_RECORD and ros2_profile.METADATA_KEY in record.metadata:
            info = yaml.safe_load(record.metadata[ros2_profile.METADATA_KEY]) or {}
            return info.get("rosbag2_bagfile_information", info)
    return {}


def _fresh_information(file_name: str, channels, schemas, counts: Counter, times: list[int], old: dict) -> dict:
    """rosbag2_bagfile_information of the trimmed file: its own counts, topics, start, duration;
    the type hashes and custom data carried over from the source's record."""
    hashes = {t["topic_metadata"]["name"]: t["topic_metadata"].get("type_description_hash", "")
              for t in old.get("topics_with_message_count") or []}
    records = [ros2_profile.TopicRecord(c.topic, schemas[c.schema_id].name, ros2_profile.offered_qos(c.metadata),
                                        hashes.get(c.topic, ""), counts[c.topic]) for c in channels]
    return ros2_profile.bagfile_information(file_name, records, min(times, default=0), max(times, default=0),
                                            old.get("custom_data") or {})


# what an offline re-estimation reads, plus the true hand wrench for plots (resolved names)
RESULT, MOTION_STATE = topics.absolute(topics.ESTIMATE_RESULT), topics.absolute(topics.MOTION_STATE)
RUN_TOPICS = [topics.absolute(t) for t in (*topics.SENSORS, topics.ESTIMATE_PROGRESS, topics.ESTIMATE_RESULT,
                                           topics.MOTION_STATE,
                                           *(topics.ground_truth_hand(h, "wrench") for h in names.HANDS))]


def trim_to_run(source: str | Path, output: str | Path, before: float = 0.0, after: float = 1.0) -> dict:
    """Keep the recorded estimation run, from `before` s ahead of its first tick (0: the cut starts
    at the run's first tick, so an estimator fed by bag_player starts on the same tick) to `after` s
    past its result, with the motion state it ran in (bag_player replays it first)."""
    from escher_core.bag.reader import BagReader
    with BagReader(source) as reader:
        results = [m for _, _, m in reader.messages([RESULT])]
    if not results:
        raise BagError(f"bag {source}: no {RESULT}: not a recorded estimation run")
    last = results[-1]
    start = int(round((last.start_time - before) * 1e9))
    stop = int(round((last.start_time + last.elapsed + after) * 1e9))
    return trim_bag(source, output, RUN_TOPICS, start, stop, latched=(MOTION_STATE,))
