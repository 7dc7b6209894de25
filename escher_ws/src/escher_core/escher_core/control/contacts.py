"""The contacts the momentum controller may use, one record each (thesis 4.3): which surface, its
friction, how much force it may carry and how hard it is held still.

Every contact of the robot model (escher_core.model.names.CONTACT_FRAMES) has a record; the motion
manager's ContactSet sets the loading weights. A contact is in this tick's QP while its weight is
> 0; the weight scales its force limit (sum of rho <= weight * max_force), so a ramp of the weight is
the force-limit ramp of a contact switching on or off. Nothing else distinguishes feet from hands:
a new contact is a new frame in names.CONTACT_FRAMES (and the URDF) and a friction default in
config/momentum_controller.yaml.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from escher_core.contact.pyramid import contact_wrench_matrix, pyramid_basis
from escher_core.model.names import HANDS, check_contact


@dataclass
class Contact:
    name: str
    points: np.ndarray       # (4, 3) m, corner points in the contact frame (z = normal)
    mu: float                # friction coefficient of its inner pyramid
    max_force: float         # N, cap of sum(rho) at loading weight 1
    weight: float = 0.0      # loading weight in [0, 1]; 0 = not a contact
    task_scale: float = 1.0  # scale in [0, 1] of its not-accelerating task weight (4.3.2)
    _map: tuple = field(default=(None, None), repr=False)

    @property
    def active(self) -> bool:
        return self.weight > 0.0

    def local_map(self) -> np.ndarray:
        """G (6, 16): [force; moment about the frame origin] in the contact frame = G @ rho (eq. 3.8).
        Constant for a given mu (the corners and the basis do not move in that frame)."""
        if self._map[0] != self.mu:
            self._map = (self.mu, contact_wrench_matrix(self.points, pyramid_basis(self.mu), np.zeros(3)))
        return self._map[1]


def make_contacts(model, config) -> dict[str, Contact]:
    """A record per contact of `model`, friction and force limit from `config`, all unloaded."""
    contacts = {name: Contact(name, geom.points, 0.0, 0.0) for name, geom in model.contacts.items()}
    configure(contacts, config)
    return contacts


def configure(contacts: dict[str, Contact], config) -> None:
    """Friction and force limits from `config` (friction.<contact>, limits.*_max_force)."""
    L = config.limits
    for name, c in contacts.items():
        c.mu = float(getattr(config.friction, name))
        c.max_force = L.hand_max_force if name in HANDS else L.foot_max_force


def set_weights(contacts: dict[str, Contact], weights: dict[str, float]) -> None:
    """Loading weights in [0, 1] by contact name (all checked before any is set)."""
    new = {}
    for name, w in weights.items():
        check_contact(name, tuple(contacts))
        w = float(w)
        if not (0.0 <= w <= 1.0):
            raise ValueError(f"contact weight of {name!r} must be in [0, 1], got {w}")
        new[name] = w
    for name, w in new.items():
        contacts[name].weight = w


def active(contacts: dict[str, Contact]) -> tuple[str, ...]:
    """The names of the loaded contacts, in the model's order (the QP's layout)."""
    return tuple(name for name, c in contacts.items() if c.active)
