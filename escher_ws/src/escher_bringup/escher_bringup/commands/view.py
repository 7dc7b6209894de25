"""`escher view`: the live view of a running graph (the live_view node, run in this process) at
http://HOST:PORT; `--view` on `escher demo` and `escher launch` starts the same node with the graph.
Ctrl-C stops it."""
from __future__ import annotations

import argparse

from escher_core import topics


def add_view_arguments(p: argparse.ArgumentParser) -> None:
    """--view and --view-port of `escher demo` and `escher launch`."""
    p.add_argument("--view", action="store_true", help="serve the live view (http://127.0.0.1:PORT) while it runs")
    p.add_argument("--view-port", type=int, default=8080, help="TCP port of the live view (default 8080)")


def register(sub) -> None:
    from escher_bringup.commands.launch import namespace_argument
    p = sub.add_parser("view", help="the robot in 3D in a web page while a graph runs (http://127.0.0.1:PORT)")
    p.add_argument("--port", type=int, default=8080, help="TCP port of the page (default 8080)")
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1, this machine only)")
    p.add_argument("--namespace", default="", type=namespace_argument, help="the graph's namespace, e.g. r1")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from escher_bringup import live_view
    from escher_bringup.graph import namespace_args, ros_args
    params = {"host": args.host, "port": args.port}
    return live_view.main([topics.LIVE_VIEW, *ros_args(params), *namespace_args(args.namespace)])
