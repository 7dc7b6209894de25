"""`escher bag info|plot|estimate|trim PATH`: offline bag tools, no ROS process needed (`escher
bag record|play` run the recorder and player nodes: commands/bag_nodes.py).

Every bag problem is reported as one line `escher bag <cmd>: error: bag <file>: <problem>` on
stderr with exit status 1, never a traceback. A truncated bag (a recorder killed before close) is
read from its complete chunks: the command prints what they hold, one line
`escher bag <cmd>: warning: bag <file>: truncated ...: recovered N messages, S s ...` on stderr,
and exits with status 1 (the bag is damaged, the output covers only the recovered part).
With --json the output is strict JSON (null for a NaN) and an error is also
{"success": false, "error": ...} on stdout.
"""
from __future__ import annotations

import argparse
import os
import sys

from escher_bringup.commands import output
from escher_core import topics

# bags store resolved names
PROGRESS_TOPIC = topics.absolute(topics.ESTIMATE_PROGRESS)
ANKLE_TOPICS = {foot: topics.absolute(name) for foot, name in topics.ANKLE_FT.items()}
EXIT_BAG_ERROR = 1


def register(subparsers) -> None:
    bag = subparsers.add_parser("bag", help="inspect, plot and re-estimate recorded MCAP bags")
    sub = bag.add_subparsers(dest="bag_command", metavar="BAG_COMMAND", required=True)

    info = sub.add_parser("info", help="topics, types, message counts and duration of a bag")
    info.add_argument("path", help="rosbag2 directory or .mcap file")
    info.add_argument("--json", action="store_true", help="print the summary as JSON")
    info.add_argument("--no-verify", action="store_true",
                      help="read only the summary (default: read every message, check CRCs)")
    info.set_defaults(func=_guarded(run_info))

    plot = sub.add_parser("plot", help="plot F_T, F_N, mu and the ankle vertical forces")
    plot.add_argument("path", help="rosbag2 directory or .mcap file")
    plot.add_argument("-o", "--output", required=True, help="image file to write, e.g. out.png")
    plot.set_defaults(func=_guarded(run_plot))

    est = sub.add_parser("estimate",
                         help="re-run the friction estimator core on the recorded sensor topics")
    est.add_argument("path", help="rosbag2 directory or .mcap file")
    est.add_argument("--run", type=int, default=1, metavar="N",
                     help="the N-th estimation run of the recording (default 1: the first)")
    est.add_argument("--json", action="store_true", help="print the result as JSON")
    est.set_defaults(func=_guarded(run_estimate))

    trim = sub.add_parser("trim", help="keep only the estimation run (zstd-compressed MCAP), e.g. for bags/")
    trim.add_argument("path", help="rosbag2 directory or .mcap file")
    trim.add_argument("-o", "--output", required=True, help=".mcap file to write")
    trim.set_defaults(func=_guarded(run_trim))

    from escher_bringup.commands import bag_nodes
    bag_nodes.register(sub)


def _guarded(func):
    """Turn BagError (and bad arguments found late) into one stderr line and exit status 1."""
    def run(args: argparse.Namespace) -> int:
        from escher_core.bag import BagError
        try:
            return func(args)
        except BagError as err:
            print(f"escher bag {args.bag_command}: error: {err}", file=sys.stderr)
            output.json_error(args, str(err))
            return EXIT_BAG_ERROR
        except BrokenPipeError:  # e.g. `escher bag info X | head`: the reader went away
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return 0
    return run


def run_trim(args: argparse.Namespace) -> int:
    from escher_core.bag.trim import trim_to_run
    done = trim_to_run(args.path, args.output)
    print(f"{args.output}: {done['messages']} messages, {done['bytes'] / 1e6:.1f} MB")
    return 0


def _truncated(args: argparse.Namespace, path, truncation) -> int:
    """The exit status for a bag read whole (0) or from the complete chunks of a truncated file
    (EXIT_BAG_ERROR, after one warning line on stderr)."""
    if truncation is None:
        return 0
    print(f"escher bag {args.bag_command}: warning: bag {path}: {truncation.describe()}",
          file=sys.stderr)
    return EXIT_BAG_ERROR


def run_info(args: argparse.Namespace) -> int:
    from escher_core.bag import bag_info
    info = bag_info(args.path, verify=not args.no_verify, recover=True)
    if args.json:
        print(output.dumps(info.as_dict(), indent=2))
        return _truncated(args, info.path, info.truncation)
    print(f"bag:       {info.path}")
    print(f"duration:  {info.duration:.3f} s")
    print(f"start:     {_seconds(info.start_ns)} s")
    print(f"end:       {_seconds(info.end_ns)} s")
    print(f"messages:  {info.message_count}")
    print("topics:")
    width = max((len(t) for t in info.topics), default=0)
    for name, topic in info.topics.items():
        print(f"  {name:<{width}}  {topic.count:>8}  {topic.msgtype}")
    sys.stdout.flush()
    return _truncated(args, info.path, info.truncation)


def _seconds(ns: int) -> str:
    """ns as exact decimal seconds (a float loses the ns of an epoch time)."""
    return f"{ns // 1_000_000_000}.{ns % 1_000_000_000:09d}"


def run_plot(args: argparse.Namespace) -> int:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from escher_core.bag import BagError, BagReader

    with BagReader(args.path, recover=True) as reader:
        path, truncation = reader.path, reader.truncation
        present = reader.info().topics
        wanted = [t for t in (PROGRESS_TOPIC, *ANKLE_TOPICS.values()) if t in present]
        if not wanted:
            raise BagError(f"bag {reader.path}: nothing to plot: it has none of "
                           f"{PROGRESS_TOPIC}, {', '.join(ANKLE_TOPICS.values())}")
        t0 = reader.info().start_ns
        series: dict[str, list] = {t: [] for t in wanted}
        for topic, stamp, msg in reader.messages(wanted):
            series[topic].append(((stamp - t0) * 1e-9, msg))

    progress = series.get(PROGRESS_TOPIC, [])
    rows = 3 if progress else 1
    fig, axes = plt.subplots(rows, 1, sharex=True, figsize=(9, 2.8 * rows), squeeze=False)
    axes = axes[:, 0]
    if progress:
        t = [s for s, _ in progress]
        ax = axes[0]
        ax.plot(t, [m.f_t for _, m in progress], label="F_T measured (eq. 5.3)")
        ax.plot(t, [m.f_n for _, m in progress], label="F_N measured (eq. 5.3)")
        ax.plot(t, [m.f_t_desired for _, m in progress], "--", label="F_T,d")
        ax.plot(t, [m.f_n_desired for _, m in progress], "--", label="F_N,d")
        ax.set_ylabel("hand force [N]")
        ax.legend(loc="best", fontsize="small")
        ax = axes[1]
        ax.plot(t, [m.mu for _, m in progress], label="mu = F_T / F_N")
        ax.plot(t, [m.mu_s for _, m in progress], label="mu_s estimate (eq. 5.4)")
        ax.set_ylabel("friction coefficient [-]")
        ax.legend(loc="best", fontsize="small")
    ax = axes[-1]
    for foot, topic in ANKLE_TOPICS.items():
        if series.get(topic):
            ax.plot([s for s, _ in series[topic]], [m.wrench.force.z for _, m in series[topic]],
                    label=f"{foot} ankle F_z")
    ax.set_ylabel("ankle force z [N]")
    if any(series.get(t) for t in ANKLE_TOPICS.values()):
        ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("time since bag start [s]")
    fig.suptitle(str(args.path), fontsize="small")
    fig.tight_layout()
    try:
        fig.savefig(args.output, dpi=110)
    except (OSError, ValueError) as err:
        raise BagError(f"bag {args.path}: cannot write plot {args.output}: {err}") from None
    finally:
        plt.close(fig)
    print(f"wrote {args.output} ({', '.join(wanted)})", flush=True)
    return _truncated(args, path, truncation)


def run_estimate(args: argparse.Namespace) -> int:
    from escher_core.bag import BagReader
    from escher_core.friction.offline import estimate_from_bag
    with BagReader(args.path, recover=True) as reader:
        truncation = reader.truncation
        try:
            result = estimate_from_bag(reader.messages_present, run=args.run)
        except ValueError as err:  # OfflineError: the bag lacks what the estimate needs
            cut = f" [{truncation.describe()}]" if truncation else ""
            print(f"escher bag estimate: error: bag {reader.path}: {err}{cut}", file=sys.stderr)
            output.json_error(args, f"bag {reader.path}: {err}{cut}")
            return EXIT_BAG_ERROR
    if args.json:
        print(output.dumps(result, indent=2))
    else:
        for key, value in result.items():
            print(f"{key}: {value}")
    sys.stdout.flush()
    return _truncated(args, reader.path, truncation)
