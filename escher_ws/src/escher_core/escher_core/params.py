"""A node's parameters, declared once: the definition file `config/<node>.yaml`.

The file is in the format of generate_parameter_library (what ros2_controllers use): under the
node name, each parameter (nested keys make dotted names, `friction.right_hand`) has a `type`, a
`default_value`, a `description` with its units, an optional `validation` and `read_only`:

    motion_manager:
      update_rate:
        type: double
        default_value: 200.0
        description: "Hz of sim time: at most this many ticks per s"
        validation:
          gt<>: [0.0]

Types: bool, int, double (finite), string, string_array, double_array. Validations:
`gt<>`, `gt_eq<>`, `lt<>`, `lt_eq<>`, `bounds<>` ([lo, hi], inclusive), `one_of<>` ([[values]]),
`not_empty<>` ([]). A core config object is built from `ParameterSchema.check(values)`: a flat one is a frozen
dataclass deriving from `FromParameters` (its fields: a chosen set of the node's parameters); a
nested one derives from `NestedParameters` (every parameter of the file, in its groups, and no
field written in Python). The ROS side (escher_ros.parameters) declares the same parameters with
these descriptions. No rclpy here.

Rules that tie several parameters together stay in the core config that uses them.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from functools import lru_cache
from pathlib import Path
from typing import ClassVar

import yaml

from escher_core import paths

USE_SIM_TIME = "use_sim_time"   # rclpy's own parameter (the node's clock), in every definition file
TYPES = ("bool", "int", "double", "string", "string_array", "double_array")
VALIDATIONS = ("gt<>", "gt_eq<>", "lt<>", "lt_eq<>", "bounds<>", "one_of<>", "not_empty<>")


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


@dataclass(frozen=True)
class ParameterSpec:
    """One parameter of a definition file."""

    name: str                       # dotted ROS name
    type: str
    default: object
    description: str
    validation: dict = field(default_factory=dict)
    read_only: bool = False

    def accepted(self) -> str:
        """What the parameter accepts, in words (for refusals and the ROS descriptor)."""
        kind = {"bool": "true or false", "int": "an integer", "double": "a finite number",
                "string": "a string", "string_array": "a list of strings",
                "double_array": "a list of finite numbers"}[self.type]
        rules = []
        for rule, args in self.validation.items():
            if rule == "gt<>":
                rules.append(f"> {args[0]}")
            elif rule == "gt_eq<>":
                rules.append(f">= {args[0]}")
            elif rule == "lt<>":
                rules.append(f"< {args[0]}")
            elif rule == "lt_eq<>":
                rules.append(f"<= {args[0]}")
            elif rule == "bounds<>":
                rules.append(f"in [{args[0]}, {args[1]}]")
            elif rule == "one_of<>":
                rules.append("one of " + ", ".join(str(v) for v in args[0]))
            elif rule == "not_empty<>":
                rules.append("not empty")
        return kind + (" " + " and ".join(rules) if rules else "")

    def check(self, value):
        """`value` converted to the parameter's type (an int where a double is meant is fine);
        ValueError naming the parameter, the value and what is accepted otherwise."""
        converted = self._converted(value)
        if converted is None or not self._valid(converted):
            raise ValueError(f"parameter {self.name} = {value!r} is not accepted: it must be {self.accepted()}")
        return converted

    def _converted(self, value):
        t = self.type
        if t == "bool":
            return value if isinstance(value, bool) else None
        if t == "int":
            return int(value) if _is_number(value) and float(value).is_integer() else None
        if t == "double":
            return float(value) if _is_number(value) and math.isfinite(value) else None
        if t == "string":
            return value if isinstance(value, str) else None
        if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
            return None
        items = list(value)
        if t == "string_array":
            return items if all(isinstance(v, str) for v in items) else None
        ok = all(_is_number(v) and math.isfinite(v) for v in items)
        return [float(v) for v in items] if ok else None

    def _valid(self, value) -> bool:
        for rule, args in self.validation.items():
            if rule == "gt<>" and not value > args[0]:
                return False
            if rule == "gt_eq<>" and not value >= args[0]:
                return False
            if rule == "lt<>" and not value < args[0]:
                return False
            if rule == "lt_eq<>" and not value <= args[0]:
                return False
            if rule == "bounds<>" and not args[0] <= value <= args[1]:
                return False
            if rule == "one_of<>" and value not in args[0]:
                return False
            if rule == "not_empty<>" and len(value) == 0:
                return False
        return True


class ParameterSchema:
    """The parameters of one node, from its definition file."""

    def __init__(self, node: str, specs: Mapping[str, ParameterSpec], path: Path | None = None):
        self.node, self.specs, self.path = node, dict(specs), path

    @classmethod
    def from_file(cls, path: str | Path, node: str) -> "ParameterSchema":
        path = Path(path)
        data = yaml.safe_load(path.read_text()) or {}
        if set(data) != {node}:
            raise ValueError(f"{path}: the one top-level key must be the node name {node!r}, got {sorted(data)}")
        specs: dict[str, ParameterSpec] = {}
        _collect(path, data[node], "", specs)
        schema = cls(node, specs, path)
        for name, spec in specs.items():   # defaults in their type (15 -> 15.0); one refused: a broken file
            try:
                schema.specs[name] = replace(spec, default=spec.check(spec.default))
            except ValueError as err:
                raise ValueError(f"{path}: default_value of {err}") from None
        return schema

    def defaults(self) -> dict[str, object]:
        """{dotted name: default value}."""
        return {name: spec.default for name, spec in self.specs.items()}

    def check(self, values: Mapping[str, object]) -> dict[str, object]:
        """Every parameter, from `values` where given and the default elsewhere, each converted
        and validated. Unknown names: ValueError listing the accepted ones."""
        unknown = sorted(set(values) - set(self.specs))
        if unknown:
            raise ValueError(f"unknown {self.node} parameters {unknown}; accepted: {', '.join(self.specs)}")
        return {name: spec.check(values[name]) if name in values else spec.default
                for name, spec in self.specs.items()}

    @staticmethod
    def nested(values: Mapping[str, object]) -> dict:
        """Dotted names as nested dicts: {"friction.right_hand": 0.2} -> {"friction": {"right_hand": 0.2}}."""
        out: dict = {}
        for name, value in values.items():
            *groups, leaf = name.split(".")
            tree = out
            for g in groups:
                tree = tree.setdefault(g, {})
            tree[leaf] = value
        return out


def _collect(path: Path, tree: Mapping, prefix: str, out: dict[str, ParameterSpec]) -> None:
    """Walk nested groups down to the entries that have a `type` (one parameter each)."""
    for key, entry in tree.items():
        name = prefix + key
        if not isinstance(entry, Mapping):
            raise ValueError(f"{path}: {name} must be a parameter (type, default_value, description) or a group")
        if "type" not in entry:
            _collect(path, entry, name + ".", out)
            continue
        if entry["type"] not in TYPES:
            raise ValueError(f"{path}: {name} has type {entry['type']!r}; accepted: {', '.join(TYPES)}")
        missing = [k for k in ("default_value", "description") if k not in entry]
        if missing:
            raise ValueError(f"{path}: {name} lacks {', '.join(missing)}")
        validation = dict(entry.get("validation") or {})
        bad = sorted(set(validation) - set(VALIDATIONS))
        if bad:
            raise ValueError(f"{path}: {name} has validations {bad}; accepted: {', '.join(VALIDATIONS)}")
        out[name] = ParameterSpec(name, entry["type"], entry["default_value"], str(entry["description"]),
                                  validation, bool(entry.get("read_only", False)))


class FromParameters:
    """A frozen dataclass whose fields are parameters of the definition file of node `NODE`:
    each value is checked against its definition on construction (ValueError naming it); a
    subclass adds the rules between parameters in its __post_init__ after calling this one's."""

    NODE: ClassVar[str]

    def __post_init__(self) -> None:
        spec = schema(self.NODE).specs
        for f in fields(self):
            object.__setattr__(self, f.name, spec[f.name].check(getattr(self, f.name)))

    @classmethod
    def from_parameters(cls, values: Mapping[str, object]):
        """From a node's checked parameter values (those that are not the config's are left out)."""
        return cls(**{f.name: values[f.name] for f in fields(cls)})

    @classmethod
    def load(cls, **overrides):
        """The defaults of the definition file with `overrides`; unknown names raise ValueError
        listing the accepted ones."""
        return cls.from_parameters(schema(cls.NODE).check(overrides))


class ParameterGroup:
    """Read-only attributes of one group of parameters: `group.contact` is `weights.contact`."""

    def __init__(self, tree: Mapping, prefix: str = "") -> None:
        object.__setattr__(self, "_prefix", prefix)
        for key, value in tree.items():
            if hasattr(type(self), key):
                raise ValueError(f"parameter {prefix}{key}: the name is taken by {type(self).__name__}")
            object.__setattr__(self, key, ParameterGroup(value, f"{prefix}{key}.") if isinstance(value, Mapping)
                               else value)

    def __setattr__(self, name: str, value) -> None:
        raise AttributeError(f"parameter {self._prefix}{name} is read-only here; change it with set()")

    def _items(self):
        for key, value in vars(self).items():
            if not key.startswith("_"):
                yield from (value._items() if isinstance(value, ParameterGroup) else [(self._prefix + key, value)])


class NestedParameters(ParameterGroup):
    """Every parameter of node `NODE`'s definition file but use_sim_time, in the file's groups
    (`cfg.weights.contact`), checked against it on construction and on `set`. A subclass adds
    the rules between parameters in `check_rules(values)` (ValueError)."""

    NODE: ClassVar[str]

    def __init__(self, values: Mapping[str, object]) -> None:
        checked = schema(self.NODE).check(values)
        checked.pop(USE_SIM_TIME, None)
        self.check_rules(checked)
        super().__init__(ParameterSchema.nested(checked))

    @classmethod
    def check_rules(cls, values: Mapping[str, object]) -> None:
        """Rules between parameters (`values`: every one, checked, by dotted name); none here."""

    @classmethod
    def load(cls, overrides: Mapping[str, object] | None = None):
        """The file's defaults with `overrides` (dotted names); an unknown or bad one: ValueError."""
        return cls(dict(overrides or {}))

    @classmethod
    def from_parameters(cls, values: Mapping[str, object]):
        """From a node's checked parameter values (use_sim_time is left out)."""
        return cls({name: value for name, value in values.items() if name != USE_SIM_TIME})

    def flat(self) -> dict[str, object]:
        """{dotted name: value} of every parameter."""
        return dict(self._items())

    def set(self, name: str, value) -> None:
        """Change one parameter (dotted name), checked like the start values; ValueError (naming
        it and what is accepted) changes nothing."""
        values = self.flat()
        if name not in values:
            raise ValueError(f"unknown {self.NODE} parameter {name!r}; accepted: {', '.join(values)}")
        values[name] = schema(self.NODE).specs[name].check(value)
        self.check_rules(values)
        *groups, leaf = name.split(".")
        group = self
        for g in groups:
            group = getattr(group, g)
        object.__setattr__(group, leaf, values[name])


@lru_cache(maxsize=None)
def schema(node: str) -> ParameterSchema:
    """The definition file of `node`: config/<node>.yaml."""
    return ParameterSchema.from_file(paths.config(f"{node}.yaml"), node)
