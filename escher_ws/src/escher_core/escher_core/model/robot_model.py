"""Free-flyer Pinocchio model of robot_description/escher.urdf (thesis eq. 3.1 / 4.1 terms).

Conventions (docs/architecture.md):
- q = [base position (m, world), base quaternion x y z w, 38 joint angles (rad)]  (nq = 45)
- v = [base linear velocity, base angular velocity (both in the pelvis frame), joint rates]
  (nv = 44), i.e. Pinocchio's free-flyer convention (v_base = [R^T v_world, R^T omega_world]).
- joint order: `RobotModel.joint_names`, the order of the revolute joints in the URDF file
  (the order of EscherWorld.joint_names).  If Pinocchio's depth-first order differs, q and v are
  permuted internally; every vector in and out of this class is in `joint_names` order.
- Jacobians are LOCAL_WORLD_ALIGNED: rows [linear (world axes) at the frame origin; angular];
  contact_J_local is the same in the contact frame's own axes (LOCAL: J_local = diag(R^T, R^T) J,
  so J_local^T w is the generalized force of a contact-frame wrench w).

One `update(q, v)` per control tick computes everything the controller needs: M, h, CoM and its
velocity, the centroidal momentum matrix A and A_dot v, contact frame placements, Jacobians and
J_dot v (classical acceleration at zero qdd); the contact frames' quantities (contact_pose,
contact_J, contact_J_local, contact_Jdot_v, contact_vel) are computed when first read
(model/contact_frames.py).
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from escher_core import paths
from escher_core.model.contact_frames import ContactFrames
from escher_core.model.names import CONTACT_FRAMES
from escher_core.rotations import quat_to_matrix

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED    # frame_motion's axes (the contact frames': model/contact_frames.py)


@dataclass(frozen=True)
class ContactGeometry:
    """A contact surface: its frame and the corner points (n, 3) in that frame (z = 0)."""

    name: str
    frame: str
    frame_id: int
    points: np.ndarray  # (4, 3) in the contact frame, m


def _rpy_xyz(elem) -> pin.SE3:
    """SE3 of a URDF <origin xyz rpy> element (identity when missing)."""
    if elem is None:
        return pin.SE3.Identity()
    xyz = np.array([float(s) for s in elem.get("xyz", "0 0 0").split()])
    rpy = np.array([float(s) for s in elem.get("rpy", "0 0 0").split()])
    return pin.SE3(pin.rpy.rpyToMatrix(rpy), xyz)


class RobotModel:
    """Pinocchio free-flyer model with the per-tick quantities of the momentum controller."""

    def __init__(self, urdf_path: str | Path | None = None,
                 contact_frames: dict[str, str] | None = None):
        self.urdf_path = Path(urdf_path) if urdf_path is not None else paths.robot_description("escher.urdf")
        if not self.urdf_path.is_file():
            raise FileNotFoundError(f"robot URDF not found: {self.urdf_path}")
        self.model = pin.buildModelFromUrdf(str(self.urdf_path), pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        m = self.model
        self.nq, self.nv = m.nq, m.nv
        self.nj = self.nv - 6
        tree = ET.parse(self.urdf_path).getroot()
        urdf_order = [j.get("name") for j in tree.findall("joint")
                      if j.get("type") in ("revolute", "continuous", "prismatic")]
        pin_order = [m.names[i] for i in range(2, m.njoints)]
        if sorted(urdf_order) != sorted(pin_order):
            raise ValueError("URDF and Pinocchio joint sets differ: "
                             f"{sorted(set(urdf_order) ^ set(pin_order))}")
        for i in range(2, m.njoints):
            if m.joints[i].nq != 1 or m.joints[i].nv != 1:
                raise ValueError(f"joint {m.names[i]} has nq={m.joints[i].nq}; only 1-DoF joints are supported")
        self.joint_names: list[str] = urdf_order
        # pin_of[i]: index in Pinocchio's joint vector of joint_names[i]
        pin_of = np.array([pin_order.index(n) for n in urdf_order])
        self._identity_order = bool(np.all(pin_of == np.arange(self.nj)))
        self._pin_of = pin_of
        self._q_idx = np.concatenate([np.arange(7), 7 + pin_of])      # q_pin = q[_q_perm]
        self._v_idx = np.concatenate([np.arange(6), 6 + pin_of])      # column j of pin = ...
        # q_pin[7 + pin_of[i]] = q_user[7 + i]  -> q_pin = q_user[inverse]
        inv = np.empty(self.nj, dtype=int)
        inv[pin_of] = np.arange(self.nj)
        self._q_from_user = np.concatenate([np.arange(7), 7 + inv])
        self._v_from_user = np.concatenate([np.arange(6), 6 + inv])
        self._v_to_user = self._v_idx  # user index i -> pin index: x_user = x_pin[_v_idx]

        self.mass = float(pin.computeTotalMass(m))
        self.effort_limits = np.asarray(m.effortLimit[6:], dtype=float)[pin_of].copy()
        self.velocity_limits = np.asarray(m.velocityLimit[6:], dtype=float)[pin_of].copy()
        self.lower_limits = np.asarray(m.lowerPositionLimit[7:], dtype=float)[pin_of].copy()
        self.upper_limits = np.asarray(m.upperPositionLimit[7:], dtype=float)[pin_of].copy()
        self.gravity = np.array(m.gravity.linear, dtype=float)

        self.contacts: dict[str, ContactGeometry] = {}
        links = {ln.get("name"): ln for ln in tree.findall("link")}
        for name, frame in (contact_frames or CONTACT_FRAMES).items():
            if not m.existFrame(frame):
                raise ValueError(f"contact frame {frame!r} (contact {name!r}) is not in {self.urdf_path.name}")
            fid = m.getFrameId(frame)
            self.contacts[name] = ContactGeometry(name, frame, fid, self._corner_points(fid, links))
        self.contact_names = list(self.contacts)
        self._zero_v = np.zeros(self.nv)
        # per-contact frame quantities of the last update(), computed when first asked for
        self._frames = ContactFrames(m, self.data, {n: c.frame_id for n, c in self.contacts.items()},
                                     None if self._identity_order else self._v_to_user)
        f = self._frames
        self.contact_pose, self.contact_J, self.contact_J_local = f.pose, f.J, f.J_local
        self.contact_Jdot_v, self.contact_vel = f.Jdot_v, f.vel
        self._updated = False
        # does computeAllTerms fill both triangles of M (version-dependent)?
        qr = pin.randomConfiguration(m, -np.ones(m.nq), np.ones(m.nq))
        pin.computeAllTerms(m, self.data, qr, np.zeros(m.nv))
        Mr = self.data.M
        self._m_full = bool(np.abs(np.tril(Mr, -1)).max() > 0 and np.allclose(Mr, Mr.T, atol=1e-12))

    # ---------------------------------------------------------------- geometry from the URDF
    def _corner_points(self, fid: int, links: dict) -> np.ndarray:
        """Corners (4, 3) of the collision box face lying in the contact frame's x-y plane."""
        m = self.model
        f = m.frames[fid]
        best, best_area = None, 0.0
        for cand in m.frames:
            if cand.type != pin.FrameType.BODY or cand.parentJoint != f.parentJoint:
                continue
            link = links.get(cand.name)
            if link is None:
                continue
            for col in link.findall("collision"):
                box = col.find("geometry/box")
                if box is None:
                    continue
                size = np.array([float(s) for s in box.get("size").split()])
                # box -> link -> joint -> contact frame
                c_M_box = f.placement.actInv(cand.placement.act(_rpy_xyz(col.find("origin"))))
                half = 0.5 * size
                corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
                pts = (c_M_box.rotation @ corners.T).T + c_M_box.translation
                on_face = np.abs(pts[:, 2]) < 1e-4
                if on_face.sum() != 4 or np.any(pts[~on_face, 2] < 0.0):
                    continue
                face = pts[on_face]
                area = np.ptp(face[:, 0]) * np.ptp(face[:, 1])
                if area > best_area:
                    best, best_area = face, area
        if best is None:
            raise ValueError(f"no collision box has a face in the x-y plane of frame {f.name!r} "
                             "(with the box on the +z side); cannot place the contact points")
        # order: (+x,+y), (-x,+y), (-x,-y), (+x,-y)
        ang = np.arctan2(best[:, 1], best[:, 0])
        order = np.argsort(np.mod(ang, 2 * np.pi))
        pts = best[order].copy()
        pts[:, 2] = 0.0
        return pts

    # ---------------------------------------------------------------- structural sparsity
    def _dofs_of_joints(self, joint_ids) -> np.ndarray:
        m = self.model
        cols = [np.arange(m.idx_vs[j], m.idx_vs[j] + m.nvs[j]) for j in joint_ids if j > 0]
        pin_cols = np.concatenate(cols) if cols else np.zeros(0, dtype=int)
        # pin dof -> user dof
        to_user = np.empty(self.nv, dtype=int)
        to_user[self._v_from_user] = np.arange(self.nv)
        return np.sort(to_user[pin_cols])

    def jacobian_support(self, name: str) -> np.ndarray:
        """Columns (user order) where the Jacobian of contact `name` can be nonzero."""
        j = self.model.frames[self.contacts[name].frame_id].parentJoint
        return self._dofs_of_joints(list(self.model.supports[j]))

    def mass_matrix_pattern(self) -> np.ndarray:
        """Boolean (nv, nv): entries of M that can be nonzero (ancestor/descendant dof pairs)."""
        m = self.model
        pat = np.zeros((self.nv, self.nv), dtype=bool)
        for j in range(1, m.njoints):
            anc = self._dofs_of_joints(list(m.supports[j]))
            own = self._dofs_of_joints([j])
            pat[np.ix_(own, anc)] = True
            pat[np.ix_(anc, own)] = True
        return pat

    # ---------------------------------------------------------------- conversions
    def neutral_q(self) -> np.ndarray:
        """q with the base at the origin, identity orientation and all joints at 0 (nq,)."""
        q = np.zeros(self.nq)
        q[6] = 1.0
        return q

    def check_state(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q with its quaternion normalised, v) as float vectors; ValueError for a wrong size, a
        non-finite entry or a quaternion norm off 1 by more than 1e-3 (nothing changed then)."""
        q = np.asarray(q, dtype=float).reshape(-1)
        v = np.asarray(v, dtype=float).reshape(-1)
        if q.shape != (self.nq,):
            raise ValueError(f"q must have {self.nq} entries ([pos 3, quat xyzw 4, joints {self.nj}]), got {q.shape[0]}")
        if v.shape != (self.nv,):
            raise ValueError(f"v must have {self.nv} entries ([v_base 3, w_base 3, qdot {self.nj}]), got {v.shape[0]}")
        if not math.isfinite(q.sum() + v.sum()):      # a nan or inf anywhere makes the sum non-finite
            raise ValueError("q and v must be finite")
        quat = q[3:7]
        nrm = math.sqrt(quat @ quat)
        if abs(nrm - 1.0) > 1e-3:
            raise ValueError(f"base quaternion (x y z w) must have unit norm, got norm {nrm:.4f}")
        q = q.copy()
        q[3:7] /= nrm
        return q, v

    # ---------------------------------------------------------------- per-tick update
    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        """Compute all per-tick quantities at state (q, v) (user joint order)."""
        q, v = self.check_state(q, v)
        self.q, self.v = q, v
        m, d = self.model, self.data
        if self._identity_order:
            qp, vp = q, v
        else:
            qp, vp = q[self._q_from_user], v[self._v_from_user]
        pin.computeAllTerms(m, d, qp, vp)                 # M (upper), nle, J, com, vcom, Ag, hg
        pin.computeCentroidalMomentumTimeVariation(m, d, qp, vp, self._zero_v)  # dhg = Adot v, a = 0
        pin.updateFramePlacements(m, d)
        idx = None if self._identity_order else self._v_to_user
        M = d.M.copy() if self._m_full else np.triu(d.M) + np.triu(d.M, 1).T
        self.M = M if idx is None else M[np.ix_(idx, idx)]
        self.h = d.nle.copy() if idx is None else d.nle[idx]
        self.com = d.com[0].copy()
        self.vcom = d.vcom[0].copy()
        self.A = d.Ag.copy() if idx is None else d.Ag[:, idx]   # rows: [linear; angular about CoM]
        self.hg = d.hg.vector.copy()                            # [linear; angular]
        self.Adot_v = d.dhg.vector.copy()
        self.base_rotation = quat_to_matrix(q[3:7])             # pelvis orientation R (3, 3), world
        self._frames.reset()
        self._updated = True

    def update_kinematics(self, q: np.ndarray, v: np.ndarray) -> None:
        """Only the CoM, its velocity and the frame placements at (q, v): what an observer such as
        the eq. 5.3 hand-force estimate reads (no M, h, A or Jacobians). Then com, vcom and
        frame_placement() are valid; the dynamics quantities keep their last update() values."""
        q, v = self.check_state(q, v)
        self._frames.materialize()          # the contact frames keep their update() values
        self.q, self.v = q, v
        self.base_rotation = quat_to_matrix(q[3:7])
        qp, vp = (q, v) if self._identity_order else (q[self._q_from_user], v[self._v_from_user])
        pin.centerOfMass(self.model, self.data, qp, vp)    # forward kinematics + com, vcom
        pin.updateFramePlacements(self.model, self.data)
        self.com = self.data.com[0].copy()
        self.vcom = self.data.vcom[0].copy()

    # ---------------------------------------------------------------- queries after update()
    def contact_points_world(self, name: str) -> np.ndarray:
        """Corner points (4, 3) of contact `name` in the world at the last update()."""
        p, R = self.contact_pose[name]
        return self.contacts[name].points @ R.T + p

    def frame_placement(self, frame: str) -> tuple[np.ndarray, np.ndarray]:
        """(position (3,), rotation (3, 3)) of any model frame in the world at the last update()."""
        oMf = self.data.oMf[self.model.getFrameId(frame)]
        return oMf.translation.copy(), oMf.rotation.copy()

    def frame_motion(self, frame: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(position (3,), rotation (3, 3), Jacobian J (6, nv), J_dot v (6,), velocity (6,)) of any
        model frame at the last update(), in world axes at the frame origin (LOCAL_WORLD_ALIGNED):
        what the contact frames have every tick, for one more frame (e.g. the head)."""
        m, d = self.model, self.data
        fid = m.getFrameId(frame)
        if fid >= len(m.frames):
            raise ValueError(f"robot model has no frame {frame!r}")
        oMf = d.oMf[fid]
        J = pin.getFrameJacobian(m, d, fid, _LWA)
        acc = pin.getFrameClassicalAcceleration(m, d, fid, _LWA)
        vel = pin.getFrameVelocity(m, d, fid, _LWA)
        return (oMf.translation.copy(), oMf.rotation.copy(), J if self._identity_order else J[:, self._v_to_user],
                np.concatenate([acc.linear, acc.angular]), np.concatenate([vel.linear, vel.angular]))

    def gravity_torques(self, q: np.ndarray) -> np.ndarray:
        """Generalized gravity vector g(q) (nv,) in user order (base rows included)."""
        q, _ = self.check_state(q, np.zeros(self.nv))
        qp = q if self._identity_order else q[self._q_from_user]
        g = pin.computeGeneralizedGravity(self.model, self.data, qp)
        return g.copy() if self._identity_order else g[self._v_to_user]

    def com_position(self, q: np.ndarray) -> np.ndarray:
        """CoM (3,) at configuration q without touching the per-tick cache."""
        q, _ = self.check_state(q, np.zeros(self.nv))
        qp = q if self._identity_order else q[self._q_from_user]
        return pin.centerOfMass(self.model, self.model.createData(), qp).copy()
