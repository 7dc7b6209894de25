"""A node's parameters from its definition file (escher_core.params): declared, validated, watched.

Every escher node does the same: `NodeParameters(node)` declares each parameter of
config/<node>.yaml with its description and what it accepts (ros2 param describe shows them),
checks the values given at start (-p, --params-file) against the file, and raises ValueError
naming the first one refused (run_node then exits 2 with that line). A later change through the
parameter services is checked the same way and refused with the reason; read_only ones cannot
change; a node that applies changes while it runs passes `on_change`. `use_sim_time` takes the
file's default unless the command line sets it.
"""
from __future__ import annotations

from collections.abc import Callable

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from escher_core.params import USE_SIM_TIME, ParameterSchema, schema


class NodeParameters:
    """The checked values of a node's parameters: `values[name]` (dotted names, SI units)."""

    def __init__(self, node: Node, parameters: ParameterSchema | None = None,
                 on_change: Callable[[dict[str, object]], None] | None = None) -> None:
        """on_change(changes): a run-time change, checked, {name: value}, before `values` takes it;
        a ValueError it raises refuses the change with its message."""
        self.node = node
        self.on_change = on_change
        self.schema = parameters or schema(node.get_name())
        given = {}
        for name, spec in self.schema.specs.items():
            if name == USE_SIM_TIME:
                continue
            descriptor = ParameterDescriptor(description=spec.description, additional_constraints=spec.accepted(),
                                             read_only=spec.read_only, dynamic_typing=True)
            given[name] = node.declare_parameter(name, spec.default, descriptor).value
        self.values = self.schema.check(given)
        if USE_SIM_TIME in self.schema.specs:
            self._sim_time_default()
        node.add_on_set_parameters_callback(self._on_set)

    def _sim_time_default(self) -> None:
        """use_sim_time from the file unless the command line (or a --params-file) gives it."""
        overrides = self.node._parameter_overrides   # rclpy has no public accessor for them
        value = overrides[USE_SIM_TIME].value if USE_SIM_TIME in overrides else self.schema.specs[USE_SIM_TIME].default
        self.values[USE_SIM_TIME] = self.schema.specs[USE_SIM_TIME].check(value)
        if self.node.get_parameter(USE_SIM_TIME).value != self.values[USE_SIM_TIME]:
            self.node.set_parameters([Parameter(USE_SIM_TIME, value=self.values[USE_SIM_TIME])])

    def _on_set(self, params) -> SetParametersResult:
        """All or nothing: every parameter of the file in `params` is checked first."""
        checked = {}
        for p in params:
            spec = self.schema.specs.get(p.name)
            if spec is None:
                continue          # rclpy's own (qos overrides, ...)
            try:
                checked[p.name] = spec.check(p.value)
            except ValueError as err:
                return SetParametersResult(successful=False, reason=str(err))
        if self.on_change is not None and checked:
            try:
                self.on_change(checked)
            except ValueError as err:
                return SetParametersResult(successful=False, reason=str(err))
        self.values.update(checked)
        return SetParametersResult(successful=True)
