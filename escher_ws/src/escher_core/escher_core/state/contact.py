"""Foot contact from the ankle F/T normal force, with hysteresis, and the motion manager's set.

A foot is in contact when its sensor's z force (the foot pushing the leg up, sensor frame,
escher_core.sim.sensors) rose above `on` N and has not since fallen below `off` N, and, when a
contact set is given (the motion manager's), the set names it: a foot the plan lifts is not
trusted as an anchor even while it still carries load. A set that names no foot says nothing about
the feet (the motion manager's set is empty in joint hold, with the robot standing): it is ignored.
"""
from __future__ import annotations

from collections.abc import Collection, Mapping

from escher_core.model.names import FEET, SIDE_OF


class FootContactDetector:
    def __init__(self, on: float, off: float):
        if not off < on:
            raise ValueError(f"contact hysteresis needs off < on, got off={off} N, on={on} N")
        self.on, self.off = float(on), float(off)
        self.loaded = {f: False for f in FEET}

    def __call__(self, normal_force: Mapping[str, float],
                 contact_set: Collection[str] | None = None) -> dict[str, bool]:
        """foot -> in contact, from `normal_force` (side or foot -> N) and an optional set of
        contact names; ValueError for a missing foot."""
        forces = {}
        for foot in FEET:
            side = SIDE_OF[foot]
            fz = normal_force.get(foot, normal_force.get(side))
            if fz is None:
                raise ValueError(f"no ankle normal force for {foot!r} (give it under {foot!r} or {side!r})")
            forces[foot] = float(fz)
        if contact_set is not None and not any(foot in contact_set for foot in FEET):
            contact_set = None
        out = {}
        for foot, fz in forces.items():     # all read first: a bad input changes nothing
            self.loaded[foot] = fz > (self.off if self.loaded[foot] else self.on)
            out[foot] = self.loaded[foot] and (contact_set is None or foot in contact_set)
        return out
