"""The entry point every escher node executable shares (ros2 run PKG EXE calls its main)."""
from __future__ import annotations

import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node

from escher_ros.transport import use_escher_profile


def run_node(name: str, make_node: Callable[[], Node], argv: list[str] | None = None,
             executor: Callable[[], Executor] = SingleThreadedExecutor,
             spin: Callable[[Node, Executor], None] | None = None) -> int:
    """Init rclpy, construct the node, spin it until Ctrl-C or shutdown, clean up.

    A ValueError or FileNotFoundError from the constructor is a bad parameter or file: one line
    `name: what is wrong` on stderr and exit status 2, nothing started. Otherwise exit status 0.
    `spin(node, executor)` replaces `executor.spin()` for a node with its own loop.
    """
    use_escher_profile()
    rclpy.init(args=argv if argv is not None else sys.argv)
    try:
        node = make_node()
    except (ValueError, FileNotFoundError) as err:
        print(f"{name}: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    spinner = executor()
    spinner.add_node(node)
    try:
        if spin is None:
            spinner.spin()
        else:
            spin(node, spinner)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except _rclpy.RCLError:
        if rclpy.ok():   # else a signal shut the context down in the middle of a wait: a clean exit
            raise
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
