"""The contact frames' per-tick quantities of RobotModel, computed on first use after update().

A tick of the controller reads the frames of its loaded contacts (and a swing foot's); a contact
nobody asks about costs nothing. Each is a read-only mapping contact name -> value, valid until
the next update():

    pose[name]     (p (3,), R (3, 3)): the frame's position and orientation in the world
    J[name]        (6, nv) LOCAL_WORLD_ALIGNED Jacobian: [linear at the frame origin; angular], world axes
    J_local[name]  (6, nv) LOCAL Jacobian: the same in the frame's own axes, diag(R^T, R^T) J
    Jdot_v[name]   (6,) classical acceleration of the frame at zero qdd (J_dot v), world axes
    vel[name]      (6,) spatial velocity [linear; angular], world axes
"""
from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping

import numpy as np
import pinocchio as pin

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_LOCAL = pin.ReferenceFrame.LOCAL


class _Quantity(Mapping):
    """One quantity of every contact frame; a missing entry asks the owner to compute the frame."""

    __slots__ = ("values", "_compute", "_names")

    def __init__(self, compute: Callable[[str], None], names: tuple[str, ...]):
        self.values: dict = {}
        self._compute, self._names = compute, names

    def __getitem__(self, name: str):
        try:
            return self.values[name]
        except KeyError:
            self._compute(name)
            return self.values[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)


class ContactFrames:
    def __init__(self, model: pin.Model, data: pin.Data, frame_ids: dict[str, int], v_index: np.ndarray | None):
        self._model, self._data, self._ids, self._idx = model, data, dict(frame_ids), v_index
        names = tuple(frame_ids)
        self.pose, self.J, self.J_local, self.Jdot_v, self.vel = (_Quantity(self._frame, names) for _ in range(5))

    def reset(self) -> None:
        """After a new update(): every frame is computed again when first asked for."""
        for q in (self.pose, self.J, self.J_local, self.Jdot_v, self.vel):
            q.values.clear()

    def materialize(self) -> None:
        """Compute every frame now (before the Pinocchio data moves on to another state)."""
        for name in self._ids:
            if name not in self.J.values:
                self._frame(name)

    def _frame(self, name: str) -> None:
        fid = self._ids.get(name)
        if fid is None:
            raise KeyError(f"unknown contact {name!r}; known: {', '.join(self._ids)}")
        m, d, idx = self._model, self._data, self._idx
        oMf = d.oMf[fid]
        self.pose.values[name] = (oMf.translation.copy(), oMf.rotation.copy())
        J = pin.getFrameJacobian(m, d, fid, _LWA)
        self.J.values[name] = J if idx is None else J[:, idx]
        J = pin.getFrameJacobian(m, d, fid, _LOCAL)
        self.J_local.values[name] = J if idx is None else J[:, idx]
        self.Jdot_v.values[name] = pin.getFrameClassicalAcceleration(m, d, fid, _LWA).vector.copy()
        self.vel.values[name] = pin.getFrameVelocity(m, d, fid, _LWA).vector.copy()
