"""What a support region needs to know of the robot: its mass, gravity and the size of each
contact's rectangle (the sole and palm pad collision boxes of the URDF, docs/architecture.md)."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np


@dataclass(frozen=True)
class SupportBody:
    """mass kg; gravity m/s^2 (magnitude); half_extents {contact: (a, b)} m along the contact
    frame's x and y (the corners are at (+-a, +-b, 0))."""

    mass: float
    half_extents: dict
    gravity: float = 9.81

    @classmethod
    def from_model(cls, model) -> "SupportBody":
        """From an escher_core.model.RobotModel: its mass, gravity and contact corner points."""
        half = {name: tuple(float(v) for v in np.abs(geom.points[:, :2]).max(axis=0))
                for name, geom in model.contacts.items()}
        return cls(float(model.mass), half, float(np.linalg.norm(model.gravity)) or 9.81)


@lru_cache(maxsize=1)
def escher_body() -> SupportBody:
    """ESCHER's, from robot_description/escher.urdf (read once)."""
    from escher_core.model import RobotModel
    return SupportBody.from_model(RobotModel())
