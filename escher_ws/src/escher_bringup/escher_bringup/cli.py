"""The user command `escher`: one sub-command per module in escher_bringup.commands.

Each module `escher_bringup.commands.<name>` defines
    register(subparsers) -> None   # adds its parser(s), with set_defaults(func=run)
and the chosen parser's `func(args) -> int` is the exit status.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from importlib import metadata

from escher_bringup.commands import output

# sub-command modules, imported lazily so that `escher three-link` does not load rclpy
COMMANDS = ("three_link", "launch", "estimate", "demo", "walk", "bag", "view", "support_region", "surfaces",
            "faults")


def build_parser() -> argparse.ArgumentParser:
    parser = output.ArgumentParser(
        prog="escher", description="ESCHER whole-body control and friction estimation")
    parser.add_argument("--version", action="version", version=f"escher {version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"escher_bringup.commands.{name}").register(sub)
    return parser


def version() -> str:
    """The installed version: the `escher` distribution (pip install of the repository) or, in a
    colcon install, the escher_bringup package's."""
    for distribution in ("escher", "escher_bringup"):
        try:
            return metadata.version(distribution)
        except metadata.PackageNotFoundError:
            continue
    return "unknown"


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    output.ArgumentParser.json_requested = "--json" in (sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
