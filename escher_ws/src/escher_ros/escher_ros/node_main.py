"""The entry point every escher node executable shares (ros2 run PKG EXE calls its main).

Every node refuses a bad parameter the same way: its constructor raises ValueError (escher_ros.
parameters checks each value against config/<node>.yaml), and run_node prints one line
`name: what is wrong and what is accepted` and exits 2, nothing started.
"""
from __future__ import annotations

import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from escher_ros.transport import use_escher_profile

EXIT_BAD_PARAMETER = 2


def run_node(name: str, make_node: Callable[[], Node], argv: list[str] | None = None,
             executor: Callable[[], Executor] = SingleThreadedExecutor,
             spin: Callable[[Node, Executor], int | None] | None = None, signals: bool = True) -> int:
    """Init rclpy, construct the node, spin it until Ctrl-C or shutdown, clean up.

    A ValueError or FileNotFoundError from the constructor is a bad parameter or file: one line
    `name: what is wrong` on stderr and exit status 2, nothing started. Otherwise the exit status
    is what `spin(node, executor)` returns (0 for None); it replaces `executor.spin()` for a node
    with its own loop. signals=False: rclpy installs no signal handlers (the node handles SIGINT
    and SIGTERM itself, e.g. to close a bag).
    """
    use_escher_profile()
    rclpy.init(args=argv if argv is not None else sys.argv,
               signal_handler_options=SignalHandlerOptions.ALL if signals else SignalHandlerOptions.NO)
    try:
        node = make_node()
    except (ValueError, FileNotFoundError) as err:
        print(f"{name}: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return EXIT_BAD_PARAMETER
    spinner = executor()
    spinner.add_node(node)
    status = 0
    try:
        if spin is None:
            spinner.spin()
        else:
            status = spin(node, spinner) or 0
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except _rclpy.RCLError:
        if rclpy.ok():   # else a signal shut the context down in the middle of a wait: a clean exit
            raise
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return status
