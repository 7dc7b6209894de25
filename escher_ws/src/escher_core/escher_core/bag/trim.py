"""Cut a recorded run down to what an offline re-estimation needs, as a zstd-compressed MCAP.

Keeps the chosen topics between two log times, with their schemas, channel metadata
(offered_qos_profiles) and the rosbag2 metadata record, so the result is still a ROS 2 bag that
rosbag2, Foxglove and `escher bag` open. Used to make the small sample in bags/.
"""
from __future__ import annotations

from pathlib import Path

from mcap.reader import make_reader
from mcap.writer import CompressionType, Writer

from escher_core import topics
from escher_core.bag.errors import BagError
from escher_core.bag.reader import find_mcap
from escher_core.model import names


def trim_bag(source: str | Path, output: str | Path, topics: list[str], start_ns: int, stop_ns: int,
             latched: tuple[str, ...] = (), latched_lead_ns: int = 500_000_000) -> dict:
    """Write the messages of `topics` with start_ns <= log time <= stop_ns to `output` (.mcap).

    For each topic in `latched` (state published on change, transient local), the last message
    before start_ns is kept too, logged `latched_lead_ns` ahead of start_ns, so the cut still says
    the state it began in, before its first sensor tick.

    Returns {"messages": n, "bytes": size of the output}.
    """
    src = find_mcap(source)
    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    count = 0
    try:
        with open(src, "rb") as f_in, open(output, "wb") as f_out:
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
            for record in reader.iter_metadata():
                writer.add_metadata(record.name, dict(record.metadata))
            for topic in latched:
                before = None
                for _, channel, message in reader.iter_messages(topics=[topic], end_time=start_ns):
                    before = (channel, message)
                if before is not None:
                    channel, message = before
                    writer.add_message(channel_ids[channel.id], max(0, start_ns - latched_lead_ns), message.data,
                                       message.publish_time,
                                       message.sequence)
                    count += 1
            for _, channel, message in reader.iter_messages(topics=topics, start_time=start_ns,
                                                              end_time=stop_ns + 1, log_time_order=True):
                writer.add_message(channel_ids[channel.id], message.log_time, message.data,
                                   message.publish_time, message.sequence)
                count += 1
            writer.finish()
    except (OSError, ValueError, KeyError) as err:
        raise BagError(f"bag {src}: cannot trim to {output}: {err}") from None
    return {"messages": count, "bytes": output.stat().st_size}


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
