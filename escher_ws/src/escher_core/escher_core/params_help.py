"""A node's `--help`: its parameters as the definition file config/<node>.yaml gives them (type,
default, what it accepts, units in the description), printed without starting anything."""
from __future__ import annotations

import textwrap

from escher_core.params import ParameterSchema, schema


def usage(node: str) -> str:
    """The help text of node `node` (its executable's name): how to run it and every parameter."""
    return format_help(schema(node))


def format_help(definition: ParameterSchema) -> str:
    node = definition.node
    lines = [f"usage: {node} [-h] [--ros-args -p NAME:=VALUE ... --params-file FILE ...]",
             "",
             f"The escher node {node}. Its parameters (definition file {definition.path}):", ""]
    for name, spec in definition.specs.items():
        flags = " (read-only: only at start)" if spec.read_only else ""
        lines.append(f"  {name} ({spec.type}, default {spec.default!r}){flags}")
        lines.extend(textwrap.wrap(spec.description, 96, initial_indent="      ", subsequent_indent="      "))
        lines.append(f"      accepts {spec.accepted()}")
    lines += ["", f"Set one: {node} --ros-args -p NAME:=VALUE; a file: --ros-args --params-file FILE "
                  f"({node}: ros__parameters: ...)."]
    return "\n".join(lines)
