"""Follow some parameters of another node: their values now and every change, as a ROS user
would with `ros2 param get` and a parameter event handler.

- now: a GetParameters call each time that node's parameter service appears (at start, and again
  after the node restarted), polled once per s of wall time (sim time may stand still);
- changes: /parameter_events, the messages of that node (new_parameters when it declares them,
  changed_parameters when a SetParameters call was accepted).

A value learnt from an event is not overwritten by an answer to a call sent before it.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable

from rcl_interfaces.msg import ParameterEvent
from rcl_interfaces.srv import GetParameters
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import parameter_value_to_python
from rclpy.qos import qos_profile_parameter_events

from escher_core import topics


class RemoteParameters:
    """`remote`: a node name, relative to `node`'s namespace; `names`: the parameters followed;
    `on_value(name, value)` runs in the executor for each value learnt (a Python value)."""

    def __init__(self, node: Node, remote: str, names: Iterable[str], on_value: Callable[[str, object], None],
                 poll_period: float = 1.0):
        self.node = node
        self.remote = topics.absolute(remote, node.get_namespace())     # e.g. /momentum_controller
        self.names = tuple(names)
        self.on_value = on_value
        self.client = node.create_client(GetParameters, topics.get_parameters(remote))
        node.create_subscription(ParameterEvent, topics.PARAMETER_EVENTS, self.on_event, qos_profile_parameter_events)
        self.answered = False          # the current instance of the remote node has answered
        self.pending = None
        self.since_call: set[str] = set()
        self.timer = node.create_timer(poll_period, self.poll, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def poll(self) -> None:
        ready = self.client.service_is_ready()
        if not ready:
            self.answered = False      # gone: ask again when it is back
            return
        if self.answered or self.pending is not None:
            return
        self.since_call = set()
        self.pending = self.client.call_async(GetParameters.Request(names=list(self.names)))
        self.pending.add_done_callback(self.on_answer)

    def on_answer(self, future) -> None:
        self.pending = None
        response = future.result()
        if response is None or len(response.values) != len(self.names):
            return                     # asked again at the next poll
        self.answered = True
        for name, value in zip(self.names, response.values):
            python = parameter_value_to_python(value)
            if python is not None and name not in self.since_call:
                self.on_value(name, python)

    def on_event(self, msg: ParameterEvent) -> None:
        if msg.node != self.remote:
            return
        for p in (*msg.new_parameters, *msg.changed_parameters):
            if p.name in self.names:
                self.since_call.add(p.name)
                self.on_value(p.name, parameter_value_to_python(p.value))
