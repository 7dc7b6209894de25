"""`escher bag record` and `escher bag play`: the bag_recorder and bag_player nodes, run in this
process with the command's options as their parameters (what `ros2 bag record|play` are to
rosbag2; the player publishes the bag's resolved names, as ros2 bag play does). Ctrl-C stops them as it stops the nodes: the recorder closes its bag, the player stops.
The exit status is the node's (2 for a bad parameter, with its one-line reason)."""
from __future__ import annotations

import argparse

from escher_core import topics


def register(sub) -> None:
    """Adds `record` and `play` to the `escher bag` sub-commands."""
    from escher_bringup.commands.launch import namespace_argument, params_file_argument

    record = sub.add_parser("record", help="record topics to an MCAP bag until Ctrl-C (the bag_recorder node)")
    record.add_argument("topics", nargs="*", metavar="TOPIC",
                        help="topic names or fnmatch patterns (default: the graph's run topics)")
    record.add_argument("-o", "--output", default="", help="bag directory to create (must not exist; "
                                                          "default escher_<UTC time>)")
    record.add_argument("--use-sim-time", action="store_true", help="receipt times from /clock")
    record.add_argument("--log-time", choices=("receive", "header"), default="receive",
                        help="a message's log time: its receipt (default) or its header stamp")
    play = sub.add_parser("play", help="replay an MCAP bag with /clock (the bag_player node)")
    play.add_argument("bag", help="rosbag2 directory or .mcap file")
    play.add_argument("topics", nargs="*", metavar="TOPIC", help="topic names or fnmatch patterns (default: all)")
    play.add_argument("-r", "--rate", type=float, default=1.0, help="playback speed factor (default 1.0)")
    play.add_argument("--start-offset", type=float, default=0.0, help="s after the bag's first message")
    play.add_argument("--duration", type=float, default=0.0, help="s of bag time to play (0: to the end)")
    play.add_argument("-l", "--loop", action="store_true", help="start again at the end")
    play.add_argument("--wait-for-subscribers", action="store_true",
                      help="before the first message, wait until every played topic has a subscriber")
    record.add_argument("--namespace", default="", type=namespace_argument,
                        help="resolve relative topics (the default ones) in this namespace, e.g. r1 (clock /r1/clock)")
    for p in (record, play):
        p.add_argument("--params-file", metavar="FILE", type=params_file_argument,
                       help="a ROS 2 parameter file for the node")
    record.set_defaults(func=run_record)
    play.set_defaults(func=run_play)


def node_argv(node: str, params: dict, args: argparse.Namespace) -> list[str]:
    """argv of `node` with `params`, in the namespace and with the parameter file of `args`."""
    from escher_bringup.graph import namespace_args, ros_args
    argv = [node, *ros_args(params), *namespace_args(getattr(args, "namespace", ""))]
    if args.params_file:
        argv += ["--params-file", args.params_file]
    return argv


def run_record(args: argparse.Namespace) -> int:
    from escher_bringup import bag_recorder
    params = {"topics": list(args.topics), "output": args.output, "use_sim_time": args.use_sim_time,
              "log_time": args.log_time}
    if not args.topics:
        params.pop("topics")   # an empty list has no type on the command line: the node's default
    return bag_recorder.main(node_argv(topics.BAG_RECORDER, params, args))


def run_play(args: argparse.Namespace) -> int:
    from escher_bringup import bag_player
    params = {"bag": args.bag, "topics": list(args.topics), "rate": args.rate, "start_offset": args.start_offset,
              "duration": args.duration, "loop": args.loop, "wait_for_subscribers": args.wait_for_subscribers,
              "exit_when_done": not args.loop}
    if not args.topics:
        params.pop("topics")
    return bag_player.main(node_argv(topics.BAG_PLAYER, params, args))
