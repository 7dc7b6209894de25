"""The momentum controller's parameters as the core uses them: config/momentum_controller.yaml
(the one source: defaults, descriptions with units, ranges) read by escher_core.params.

Groups of the file are attributes: `cfg.weights.contact` is the parameter `weights.contact`,
`cfg.friction.right_hand` is `friction.right_hand`. No parameter is written here; the tasks read
the config every tick, so `cfg.set(name, value)` (checked like a start value) applies next tick.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from escher_core.model.postures import POSTURES
from escher_core.params import NestedParameters


class ControllerConfig(NestedParameters):
    """Every parameter of config/momentum_controller.yaml but use_sim_time, by group."""

    NODE: ClassVar[str] = "momentum_controller"

    @classmethod
    def check_rules(cls, values: Mapping[str, object]) -> None:
        """The posture reference must be a named posture (escher_core.model.postures)."""
        if values["posture"] not in POSTURES:
            raise ValueError(f"parameter posture = {values['posture']!r} is not accepted: it must be one of "
                             f"{', '.join(POSTURES)}")
