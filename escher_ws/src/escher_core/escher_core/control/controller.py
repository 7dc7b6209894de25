"""MomentumController: one whole-body QP tick from the robot state to 38 joint torques.

    ctrl = MomentumController()                       # model + config/momentum_controller.yaml
    ctrl.activate(q, v, t)                            # handover from joint hold: hold CoM here
    ctrl.set_contact_weights({"left_foot": 1, "right_foot": 1, "right_hand": 0.5})
    ctrl.set_friction("right_hand", 0.5)
    ctrl.set_hand_wrench("right", force=[0, 0, 15.0])  # palm frame, N (z = normal)
    ctrl.set_com_target(ctrl.com_reference + [0.3, 0, 0], t, duration=3.0)
    res = ctrl.step(q, v, t)                          # res.tau: (38,) N m in model.joint_names order

The torques are tau = M_j qdd + h_j - J_c,j^T B rho (eq. 4.1, actuated rows) of the QP solution.
A failed or inaccurate solve never returns garbage: the previous command is repeated for up to
`fallback.hold_ticks` ticks, then a joint PD to the posture reference plus the joint rows of the
gravity vector is sent; `res.fallback` and `res.message` say so.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from escher_core.contact.pyramid import contact_wrench_matrix, pyramid_basis
from escher_core.control.config import CONTACTS, ControllerConfig
from escher_core.control.qp import WholeBodyQP
from escher_core.control.tasks import (AngularMomentumTask, QpLayout, ContactAccelerationTask, DcmTask,
                                       HandWrenchTask, PelvisOrientationTask, PostureTask)
from escher_core.control.tasks.dcm import ComTrajectory, dcm
from escher_core.model import RobotModel

HANDS = {"left": "left_hand", "right": "right_hand", "left_hand": "left_hand", "right_hand": "right_hand"}
_LEG_KEYS = ("hip", "knee", "ankle")


@dataclass
class ControllerResult:
    tau: np.ndarray                      # (38,) N m, model.joint_names order
    active: bool
    fallback: bool
    qp_status: str
    message: str
    solve_time: float                    # s: model update + QP build + solve
    max_violation: float                 # of the solution in the QP's own constraints
    iterations: int = 0
    qdd: np.ndarray | None = None        # (nv,)
    contacts: list[str] = field(default_factory=list)
    wrenches: dict = field(default_factory=dict)     # contact -> (6,) [f; m about the frame origin], contact frame
    world_forces: dict = field(default_factory=dict)  # contact -> (3,) N, world
    rho: dict = field(default_factory=dict)          # contact -> (16,)
    friction: dict = field(default_factory=dict)     # contact -> mu
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    vcom: np.ndarray = field(default_factory=lambda: np.zeros(3))
    dcm: np.ndarray = field(default_factory=lambda: np.zeros(3))
    dcm_ref: np.ndarray = field(default_factory=lambda: np.zeros(3))
    vrp: np.ndarray = field(default_factory=lambda: np.zeros(3))


class MomentumController:
    """Time-varying DCM momentum controller over feet and hands (thesis Ch. 3.3, 4.2-4.3)."""

    def __init__(self, model: RobotModel | None = None, config: ControllerConfig | None = None):
        self.model = model if model is not None else RobotModel()
        self.config = config if config is not None else ControllerConfig.from_yaml()
        m = self.model
        for c in CONTACTS:
            if c not in m.contacts:
                raise ValueError(f"robot model lacks contact {c!r}")
        self.friction = {c: float(getattr(self.config.friction, c)) for c in CONTACTS}
        self.contact_weights = {"left_foot": 1.0, "right_foot": 1.0, "left_hand": 0.0, "right_hand": 0.0}
        from escher_core.model.postures import posture_vector
        self._posture_vector = posture_vector
        self.q_posture = posture_vector(self.config.posture, m.joint_names)
        self.active = False
        self._qps: dict[tuple[str, ...], WholeBodyQP] = {}
        self._hand_tasks = {h: HandWrenchTask(h, m.contacts[h].points, 1.0, 1.0)
                            for h in ("left_hand", "right_hand")}
        self._last_tau: np.ndarray | None = None
        self._last_qp: WholeBodyQP | None = None
        self.hand_task_scale = {"left_hand": 1.0, "right_hand": 1.0}
        self._fail_count = 0
        self._local_maps: dict[tuple[str, float], np.ndarray] = {}
        self._build_tasks()
        self._dcm: DcmTask | None = None

    # ------------------------------------------------------------------ configuration
    def _build_tasks(self) -> None:
        cfg, m = self.config, self.model
        w, g = cfg.weights, cfg.gains
        legs = np.array([any(k in n for k in _LEG_KEYS) for n in m.joint_names])
        jw = np.where(legs, w.posture_legs, w.posture)
        self._posture_weights = jw
        # an arm whose hand is a contact follows the contact, not its posture: its posture weight
        # blends to the legs' weight with the contact's loading weight
        self._arm_mask = {h: np.array([n.startswith(h[0] + "_") and not lg for n, lg in zip(m.joint_names, legs)])
                          for h in ("left_hand", "right_hand")}
        self._posture = PostureTask(self.q_posture, jw, g.posture_kp, g.posture_kd)
        self._angular = AngularMomentumTask(w.momentum_angular, g.angular_momentum_kd)
        self._pelvis = PelvisOrientationTask(w.pelvis_orientation, g.pelvis_kp, g.pelvis_kd,
                                             getattr(self, "_pelvis_ref", None))
        self._contact_tasks = {c: ContactAccelerationTask(c, w.contact, g.contact_kd, m.jacobian_support(c))
                               for c in CONTACTS}
        for t in self._hand_tasks.values():
            t.weight_force, t.weight_torque = w.hand_wrench, w.hand_torque
        if getattr(self, "_dcm", None) is not None:
            self._dcm.weight = w.momentum_linear
            self._dcm.k = np.array([cfg.dcm.k_xi, cfg.dcm.k_xi, cfg.dcm.k_xi_z])

    def set_parameter(self, name: str, value) -> None:
        """Change one dotted parameter (e.g. 'friction.right_hand', 'weights.contact'); next tick uses it."""
        self.config.set(name, value)
        if name.startswith("friction."):
            self.friction[name.split(".", 1)[1]] = float(getattr(self.config.friction, name.split(".", 1)[1]))
        elif name.startswith("limits.") or name.startswith("qp.") or name in ("weights.lambda_qdd", "weights.lambda_rho"):
            self._qps.clear()          # structure-level settings: rebuild the QPs
        elif name == "posture":
            self.set_posture_reference(self.config.posture)
        self._build_tasks()

    def set_friction(self, contact: str, mu: float) -> None:
        """mu of one contact ('left_foot', ..., or 'left'/'right' for a hand); applied next tick."""
        contact = HANDS.get(contact, contact)
        if contact not in CONTACTS:
            raise ValueError(f"unknown contact {contact!r}; accepted: {list(CONTACTS)}")
        self.set_parameter(f"friction.{contact}", mu)

    def set_contact_weights(self, weights: dict[str, float]) -> None:
        """Loading weight in [0, 1] per contact; contacts not named keep their weight."""
        for name, wgt in weights.items():
            name = HANDS.get(name, name)
            if name not in CONTACTS:
                raise ValueError(f"unknown contact {name!r}; accepted: {list(CONTACTS)}")
            wgt = float(wgt)
            if not (0.0 <= wgt <= 1.0):
                raise ValueError(f"contact weight of {name!r} must be in [0, 1], got {wgt}")
            self.contact_weights[name] = wgt

    def set_contact_set(self, names, weights) -> None:
        """The motion manager's ContactSet: exactly these contacts, with these weights."""
        if len(names) != len(weights):
            raise ValueError(f"contact set: {len(names)} names but {len(weights)} weights")
        new = {c: 0.0 for c in CONTACTS}
        for n, wgt in zip(names, weights):
            n = HANDS.get(n, n)
            if n not in CONTACTS:
                raise ValueError(f"unknown contact {n!r}; accepted: {list(CONTACTS)}")
            new[n] = float(wgt)
        self.set_contact_weights(new)

    def set_hand_wrench(self, hand: str, force, torque=(0.0, 0.0, 0.0), weight: float = 1.0) -> None:
        """Desired wrench of a hand in its palm frame (N, N m about the palm origin); weight 0 releases."""
        if hand not in HANDS:
            raise ValueError(f"hand must be one of {sorted(HANDS)}, got {hand!r}")
        self._hand_tasks[HANDS[hand]].set(force, torque, weight)

    def set_hand_task_weight(self, hand: str, scale: float) -> None:
        """Scale in [0, 1] of a hand contact's not-accelerating task weight (thesis 4.3.2:
        manipulation_multi_contact raises it while the hand is a support)."""
        if hand not in HANDS:
            raise ValueError(f"hand must be one of {sorted(HANDS)}, got {hand!r}")
        scale = float(scale)
        if not (0.0 <= scale <= 1.0):
            raise ValueError(f"hand task weight must be in [0, 1], got {scale}")
        self.hand_task_scale[HANDS[hand]] = scale

    def clear_hand_wrench(self, hand: str) -> None:
        self.set_hand_wrench(hand, np.zeros(3), np.zeros(3), 0.0)

    def set_posture_reference(self, posture) -> None:
        """Posture-task reference: a posture name, a name->angle dict or a (38,) vector (rad)."""
        if isinstance(posture, np.ndarray) or isinstance(posture, (list, tuple)):
            qr = np.asarray(posture, dtype=float)
            if qr.shape != (self.model.nj,):
                raise ValueError(f"posture vector must have {self.model.nj} entries, got {qr.shape}")
        else:
            qr = self._posture_vector(posture, self.model.joint_names)
        self.q_posture = qr.copy()
        self._posture.q_ref = qr.copy()

    def set_com_target(self, target, t: float, duration: float | None = None) -> None:
        """Move the CoM reference to `target` (m, world) by a minimum-jerk shift from now."""
        if self._dcm is None:
            raise RuntimeError("controller is not active yet: call activate() or step() first")
        d = self.config.dcm.com_ramp_time if duration is None else float(duration)
        c_now, _, _ = self._dcm.reference(t)
        self._dcm.reference.move_to(target, t, d, c_now)

    @property
    def com_reference(self) -> np.ndarray:
        if self._dcm is None:
            raise RuntimeError("controller is not active yet")
        return self._dcm.reference.target.copy()

    # ------------------------------------------------------------------ handover
    def activate(self, q, v, t: float) -> None:
        """Take over (from joint hold): hold the current CoM, pelvis upright at its current yaw."""
        m = self.model
        m.update(q, v)
        feet_z = 0.5 * (m.contact_pose["left_foot"][0][2] + m.contact_pose["right_foot"][0][2])
        omega = self.config.dcm.omega
        if omega <= 0.0:
            omega = float(np.sqrt(-m.gravity[2] / max(0.2, m.com[2] - feet_z)))
        cfg = self.config
        self._dcm = DcmTask(cfg.weights.momentum_linear, cfg.dcm.k_xi, cfg.dcm.k_xi_z, omega)
        self._dcm.reference = ComTrajectory(m.com.copy(), t)
        R = m.base_rotation
        yaw = np.arctan2(R[1, 0], R[0, 0])
        c, s = np.cos(yaw), np.sin(yaw)
        self._pelvis_ref = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        self._pelvis.rotation_ref = self._pelvis_ref
        self.active = True
        self._fail_count = 0

    # ------------------------------------------------------------------ one tick
    def _qp_for(self, contacts: tuple[str, ...]) -> WholeBodyQP:
        qp = self._qps.get(contacts)
        if qp is None:
            cfg = self.config
            L = cfg.limits
            cost_cols = [np.arange(self.model.nv)]
            layout = QpLayout(self.model.nv, contacts)
            cost_cols += [layout.rho_cols(c) for c in contacts if c in self._hand_tasks]
            qp = WholeBodyQP(self.model, contacts, cost_cols,
                             lambda_qdd=cfg.weights.lambda_qdd, lambda_rho=cfg.weights.lambda_rho,
                             max_force={c: (L.hand_max_force if "hand" in c else L.foot_max_force) for c in contacts},
                             joint_horizon=L.joint_horizon, qdd_max=L.qdd_max,
                             eps_abs=cfg.qp.eps_abs, eps_rel=cfg.qp.eps_rel, max_iter=cfg.qp.max_iter,
                             polish=cfg.qp.polish, max_violation=cfg.qp.max_violation)
            self._qps[contacts] = qp
        return qp

    def step(self, q, v, t: float) -> ControllerResult:
        """One control tick at state (q, v) (model conventions) and time t (s)."""
        t0 = time.perf_counter()
        m = self.model
        if not self.active:
            self.activate(q, v, t)
        m.update(q, v)
        contacts = tuple(c for c in CONTACTS if self.contact_weights[c] > 0.0)
        if not contacts:
            return self._fallback(t0, "no contact is available: joint PD fallback", "no_contacts", np.inf)
        qp = self._qp_for(contacts)
        if self._last_qp is not None and self._last_qp is not qp:
            qp.warm_start_from(self._last_qp)
        self._last_qp = qp
        L = qp.layout
        jw = self._posture_weights.copy()
        for h, mask in self._arm_mask.items():
            a = self.contact_weights[h]
            if a > 0.0:
                jw[mask] = (1.0 - a) * jw[mask] + a * self.config.weights.posture_legs
        self._posture.joint_weights = jw
        terms = [self._dcm.term(m, L, t), self._angular.term(m, L), self._pelvis.term(m, L),
                 self._posture.term(m, L)]
        for c in contacts:
            term = self._contact_tasks[c].term(m, L)
            if c in self.hand_task_scale:
                term.weight = term.weight * max(self.hand_task_scale[c], 1e-3)
            terms.append(term)
        for c in contacts:
            if c in self._hand_tasks:
                ht = self._hand_tasks[c].term(L, self.friction[c])
                if ht is not None:
                    terms.append(ht)
        qp.build(terms, self.friction, self.contact_weights)
        sol = qp.solve()
        if not sol.ok:
            return self._fallback(t0, f"QP {sol.status}, constraint violation {sol.max_violation:.3g}: "
                                  "fallback", sol.status, sol.max_violation, sol.iterations)
        x = sol.x
        nv = m.nv
        qdd = x[:nv]
        gen = qp.generalized_forces()
        res = ControllerResult(np.zeros(m.nj), True, False, sol.status, "ok", 0.0, sol.max_violation,
                               sol.iterations, qdd.copy(), list(contacts))
        for c in contacts:
            rho = x[L.rho(c)]
            _, R = m.contact_pose[c]
            res.rho[c] = rho.copy()
            res.wrenches[c] = self._local_map(c) @ rho
            res.world_forces[c] = R @ res.wrenches[c][:3]
            res.friction[c] = self.friction[c]
        tau = np.clip(gen[6:], -m.effort_limits, m.effort_limits)
        res.tau = tau
        self._fill_state(res)
        self._last_tau = tau.copy()
        self._fail_count = 0
        res.solve_time = time.perf_counter() - t0
        return res

    def _local_map(self, contact: str) -> np.ndarray:
        if contact in self._hand_tasks:
            return self._hand_tasks[contact].local_map(self.friction[contact])
        key = (contact, self.friction[contact])
        G = self._local_maps.get(key)
        if G is None:
            if len(self._local_maps) > 64:
                self._local_maps.clear()
            G = self._local_maps[key] = contact_wrench_matrix(
                self.model.contacts[contact].points, pyramid_basis(self.friction[contact]), np.zeros(3))
        return G

    def _fill_state(self, res: ControllerResult) -> None:
        m = self.model
        res.com, res.vcom = m.com.copy(), m.vcom.copy()
        if self._dcm is not None:
            res.dcm = dcm(m.com, m.vcom, self._dcm.omega)
            res.dcm_ref = self._dcm.xi_ref.copy()
            res.vrp = self._dcm.r_vrp.copy()

    def hold_command(self, q, v) -> ControllerResult:
        """Joint hold while inactive: PD to the posture reference plus the joint rows of g(q)."""
        t0 = time.perf_counter()
        m, fb = self.model, self.config.fallback
        q, v = m.check_state(q, v)
        g = m.gravity_torques(q)[6:]
        tau = np.clip(fb.kp * (self.q_posture - q[7:]) - fb.kd * v[6:] + g, -m.effort_limits, m.effort_limits)
        res = ControllerResult(tau, False, False, "inactive", "joint hold (controller inactive)",
                               time.perf_counter() - t0, 0.0)
        res.com = m.com_position(q)
        return res

    def _fallback(self, t0: float, why: str, status: str, violation: float, iterations: int = 0) -> ControllerResult:
        m, fb = self.model, self.config.fallback
        self._fail_count += 1
        if self._last_tau is not None and self._fail_count <= fb.hold_ticks:
            tau = self._last_tau.copy()
            msg = f"{why} (repeating the previous command, {self._fail_count} ticks)"
        else:
            g = m.gravity_torques(m.q)[6:]
            tau = fb.kp * (self.q_posture - m.q[7:]) - fb.kd * m.v[6:] + g
            tau = np.clip(tau, -m.effort_limits, m.effort_limits)
            msg = f"{why} (joint PD with gravity compensation)"
        res = ControllerResult(tau, self.active, True, status, msg, 0.0, violation, iterations)
        self._fill_state(res)
        res.solve_time = time.perf_counter() - t0
        return res
