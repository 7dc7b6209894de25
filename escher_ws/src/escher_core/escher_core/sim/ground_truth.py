"""Ground truth of the simulated world: the true palm contact wrenches and slip, and the CoM.

For tests, plots and a command's own report only (the comms manager publishes it under
/ground_truth/): no estimator may use it.

Palm wrench: from PyBullet's contact points between the hand link and the box. PyBullet reports a
contact's lateral friction as the force on the body with the lower unique id (whatever the query
order); the normal force acts along contactNormalOnB (B -> A). Expressed in the `{l,r}_palm` frame
(F_N = +f_z), torque about the palm frame origin. CoM: Pinocchio on the exact simulated state.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pybullet as p

from escher_core.model.names import HAND_LINKS, SIDES, CONTACT_FRAMES, hand
from escher_core.rotations import cross


@dataclass(frozen=True)
class PalmTruth:
    in_contact: bool
    force: np.ndarray  # (3,) N, palm frame: force the box exerts on the hand (F_N = +f_z)
    torque: np.ndarray  # (3,) N*m, palm frame, about the palm frame origin
    slip_velocity: np.ndarray  # (3,) m/s, palm frame: palm velocity relative to the box, tangential
    sliding: bool


@dataclass(frozen=True)
class GroundTruth:
    time: float
    palms: dict  # side ("left"/"right") -> PalmTruth
    com: np.ndarray  # (3,) m, world
    com_velocity: np.ndarray  # (3,) m/s, world


class GroundTruthReader:
    """Reads the ground truth of `body` (sim/body.py) touching `box` (None: no box)."""

    def __init__(self, body, box: int | None, palm_contacts: dict, model: pin.Model):
        """palm_contacts: side -> StickSlipContact of that palm on the box (its sliding state)."""
        self.body, self.box, self.palm_contacts = body, box, palm_contacts
        self.model, self.data = model, model.createData()
        self._hand = {s: body.link_index(HAND_LINKS[hand(s)]) for s in SIDES}
        self._palm = {s: body.link_index(CONTACT_FRAMES[hand(s)]) for s in SIDES}

    def read(self, time: float) -> GroundTruth:
        palms = {s: self.palm(s) for s in SIDES}
        com, com_v = self.com()
        return GroundTruth(time, palms, com, com_v)

    def palm(self, side: str) -> PalmTruth:
        zero = np.zeros(3)
        if self.box is None:
            return PalmTruth(False, zero, zero.copy(), zero.copy(), False)
        c, robot = self.body.client, self.body.robot
        o, R = self.body.link_pose(self._palm[side])
        sign = 1.0 if robot < self.box else -1.0
        force, torque = np.zeros(3), np.zeros(3)
        pts = p.getContactPoints(robot, self.box, self._hand[side], -1, physicsClientId=c)
        for pt in pts:
            f = pt[9] * np.asarray(pt[7]) + sign * (pt[10] * np.asarray(pt[11])
                                                    + pt[12] * np.asarray(pt[13]))
            force += f
            torque += cross(np.asarray(pt[6]) - o, f)  # pt[6]: position on B (the box)
        ls = p.getLinkState(robot, self._palm[side], computeLinkVelocity=1, physicsClientId=c)
        v = R.T @ np.asarray(ls[6])
        v[2] = 0.0  # tangential part, palm frame (the box is static)
        contact = self.palm_contacts.get(side)
        sliding = bool(contact.sliding) if contact is not None else bool(
            len(pts) > 0 and np.linalg.norm(v) > 1e-3)
        return PalmTruth(len(pts) > 0, R.T @ force, R.T @ torque, v, sliding)

    def com(self) -> tuple[np.ndarray, np.ndarray]:
        """CoM position and velocity (world), from Pinocchio on the exact simulated state."""
        q, v = self.body.pinocchio_state()
        pin.centerOfMass(self.model, self.data, q, v)
        return self.data.com[0].copy(), self.data.vcom[0].copy()
