"""The contacts of a static-equilibrium support region: rectangles (soles, palm pads) or points.

A contact is a frame in the world (position, rotation) whose z axis is the contact normal, the
direction of the force the surface exerts on the robot (docs/architecture.md), a rectangle of
half extents (a, b) along the frame's x and y (a = b = 0: a point), a friction coefficient mu
(the friction pyramid of escher_core/contact/pyramid.py, inner or outer) and an optional largest
normal force (N). The rectangle's 4 corners carry the pyramid forces (thesis eq. 3.8); a point
carries one pyramid.

ESCHER's own contacts are named from escher_core.model.names (left_foot, right_foot, left_hand,
right_hand); any other unique name is accepted for other configurations.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from escher_core.model.names import FEET


def _vector(value, n: int, what: str) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be {n} numbers, got {value!r}") from None
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{what} must be {n} finite numbers, got {value!r}")
    return v


@dataclass(frozen=True)
class SupportContact:
    """One contact. position (3,) m and rotation (3, 3) of the contact frame in the world;
    half_extents (a, b) m; mu >= 0; max_normal_force N (> 0) or None for no limit."""

    name: str
    position: np.ndarray
    rotation: np.ndarray
    half_extents: tuple[float, float]
    mu: float
    max_normal_force: float | None = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"contact name must be a non-empty string, got {self.name!r}")
        w = f"contact {self.name!r}:"
        object.__setattr__(self, "position", _vector(self.position, 3, f"{w} position"))
        r = np.asarray(self.rotation, dtype=float)
        if r.shape != (3, 3) or not np.all(np.isfinite(r)) or not np.allclose(r.T @ r, np.eye(3), atol=1e-6) \
                or np.linalg.det(r) < 0:
            raise ValueError(f"{w} rotation must be a proper (3, 3) rotation matrix")
        object.__setattr__(self, "rotation", r)
        he = _vector(self.half_extents, 2, f"{w} half_extents")
        if np.any(he < 0):
            raise ValueError(f"{w} half_extents must be >= 0 m, got {he.tolist()}")
        object.__setattr__(self, "half_extents", (float(he[0]), float(he[1])))
        mu = self.mu
        if isinstance(mu, bool) or not isinstance(mu, (int, float, np.floating)) \
                or not math.isfinite(mu) or mu < 0:
            raise ValueError(f"{w} mu must be a finite number >= 0, got {mu!r}")
        object.__setattr__(self, "mu", float(mu))
        f = self.max_normal_force
        if f is not None:
            if isinstance(f, bool) or not isinstance(f, (int, float, np.floating)) \
                    or not math.isfinite(f) or f <= 0:
                raise ValueError(f"{w} max_normal_force must be a finite number > 0 N or null "
                                 f"(no limit), got {f!r}")
            object.__setattr__(self, "max_normal_force", float(f))

    @classmethod
    def from_rpy(cls, name: str, position, rpy, half_extents, mu: float,
                 max_normal_force: float | None = None) -> "SupportContact":
        """A contact whose frame has roll, pitch, yaw `rpy` (rad, URDF convention R = Rz Ry Rx)."""
        rpy = _vector(rpy, 3, f"contact {name!r}: rpy")
        return cls(name, position, Rotation.from_euler("xyz", rpy).as_matrix(), half_extents, mu,
                   max_normal_force)

    @property
    def normal(self) -> np.ndarray:
        """The contact normal (3,) in the world: the frame's z axis."""
        return self.rotation[:, 2].copy()

    @property
    def is_point(self) -> bool:
        return self.half_extents == (0.0, 0.0)

    def points(self) -> np.ndarray:
        """The force points (n, 3) in the world: the 4 rectangle corners (+-a, +-b, 0) in the
        order (+,+), (-,+), (-,-), (+,-) of RobotModel's contact points, or the one point."""
        a, b = self.half_extents
        if self.is_point:
            local = np.zeros((1, 3))
        else:
            local = np.array([[a, b, 0.0], [-a, b, 0.0], [-a, -b, 0.0], [a, -b, 0.0]])
        return local @ self.rotation.T + self.position

    def replace(self, **changes) -> "SupportContact":
        """A copy with some fields changed (e.g. mu=0.0), validated again."""
        fields = dict(name=self.name, position=self.position, rotation=self.rotation,
                      half_extents=self.half_extents, mu=self.mu,
                      max_normal_force=self.max_normal_force)
        fields.update(changes)
        return SupportContact(**fields)


def check_contacts(contacts: Sequence[SupportContact]) -> tuple[SupportContact, ...]:
    """The contacts as a tuple; ValueError when empty, not SupportContact, or names repeat."""
    contacts = tuple(contacts)
    if not contacts:
        raise ValueError("a support region needs at least one contact")
    for c in contacts:
        if not isinstance(c, SupportContact):
            raise ValueError(f"contacts must be SupportContact objects, got {type(c).__name__}")
    names = [c.name for c in contacts]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"contact names must be unique; repeated: {', '.join(repeated)}")
    return contacts


def check_mass(mass) -> float:
    """The robot's mass in kg (finite, > 0) or ValueError."""
    if isinstance(mass, bool) or not isinstance(mass, (int, float, np.floating)) \
            or not math.isfinite(mass) or mass <= 0:
        raise ValueError(f"mass must be a finite number > 0 kg, got {mass!r}")
    return float(mass)


def feet(contacts: Sequence[SupportContact]) -> tuple[SupportContact, ...]:
    """The contacts named as ESCHER's feet (names.FEET)."""
    return tuple(c for c in contacts if c.name in FEET)


def supports(contacts: Sequence[SupportContact]) -> tuple[SupportContact, ...]:
    """The other contacts (hands or any multi-contact support)."""
    return tuple(c for c in contacts if c.name not in FEET)


def normal_only(contacts: Sequence[SupportContact]) -> tuple[SupportContact, ...]:
    """The contacts with every non-foot contact frictionless (mu = 0): the thesis's
    "normal forces only" hand (Fig. 5.1 c, the blue region of Fig. 5.14)."""
    return tuple(c if c.name in FEET else c.replace(mu=0.0) for c in contacts)
