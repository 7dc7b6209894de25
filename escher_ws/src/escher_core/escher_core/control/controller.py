"""MomentumController: one whole-body QP tick from the robot state to 38 joint torques.

    ctrl = MomentumController()                       # model + config/momentum_controller.yaml
    ctrl.activate(q, v, t)                            # handover from joint hold: hold CoM here
    ctrl.set_contact_weights({"left_foot": 1, "right_foot": 1, "right_hand": 0.5})
    ctrl.set_friction("right_hand", 0.5)
    ctrl.set_hand_wrench("right_hand", force=[0, 0, 15.0])  # palm frame, N (z = normal)
    ctrl.set_com_target(ctrl.com_reference + [0.3, 0, 0], t, duration=3.0)
    ctrl.set_dcm_plan(walker.dcm, t)                  # walking: a DCM plan, swing targets, heading
    ctrl.set_swing_target("right_foot", sample); ctrl.set_pelvis_yaw(yaw)
    res = ctrl.step(q, v, t)                          # res.tau: (38,) N m in model.joint_names order

Each tick the controller builds one TaskContext (model, QP layout of the loaded contacts, time,
config, contacts) and asks every task of tasks.TASKS for its term (tasks/base.py: the interface);
the QP (qp.py) sums them. The torques are tau = M_j qdd + h_j - J_c,j^T w (eq. 4.1, actuated
rows, w = G rho the contact wrenches) of the QP solution. A failed or inaccurate solve never returns garbage: the previous command
is repeated for up to `fallback.hold_ticks` ticks, then a joint PD to the posture reference plus the
joint rows of the gravity vector is sent; `res.fallback` and `res.message` say so.
"""
from __future__ import annotations

import time

import numpy as np

from escher_core import dcm as lip
from escher_core.control import contacts as contact_set
from escher_core.control.config import ControllerConfig
from escher_core.control.qp import WholeBodyQP
from escher_core.control.result import ControllerResult
from escher_core.control.tasks import TASKS, QpLayout, Task, TaskContext
from escher_core.control.tasks.posture import NECK
from escher_core.model import RobotModel
from escher_core.model.names import CONTACTS, FEET, check_contact, check_hand
from escher_core.model.postures import posture_vector


class MomentumController:
    """Time-varying DCM momentum controller over feet and hands (thesis Ch. 3.3, 4.2-4.3)."""

    def __init__(self, model: RobotModel | None = None, config: ControllerConfig | None = None):
        self.model = model if model is not None else RobotModel()
        self.config = config if config is not None else ControllerConfig.load()
        missing = [c for c in CONTACTS if c not in self.model.contacts]
        if missing:
            raise ValueError(f"robot model lacks contacts {missing}")
        self.contacts = contact_set.make_contacts(self.model, self.config)
        contact_set.set_weights(self.contacts, {foot: 1.0 for foot in FEET})   # standing on both feet
        self.tasks: dict[str, Task] = {t.name: t for cls in TASKS for t in cls.for_robot(self.model, self.config)}
        self.active = False
        self._qps: dict[tuple[str, ...], WholeBodyQP] = {}
        self._last_tau: np.ndarray | None = None
        self._last_qp: WholeBodyQP | None = None
        self._fail_count = 0

    # ------------------------------------------------------------------ configuration
    @property
    def q_posture(self) -> np.ndarray:
        """The posture-task reference (rad, joint_names order)."""
        return self.tasks["posture"].q_ref

    @property
    def contact_weights(self) -> dict[str, float]:
        return {name: c.weight for name, c in self.contacts.items()}

    def set_parameter(self, name: str, value) -> None:
        """Change one dotted parameter (e.g. 'friction.right_hand', 'weights.contact'); next tick uses it."""
        self.config.set(name, value)
        contact_set.configure(self.contacts, self.config)
        if name.startswith("limits.") or name.startswith("qp.") or name in ("weights.lambda_qdd", "weights.lambda_rho"):
            self._qps.clear()          # structure-level settings: rebuild the QPs
        elif name == "posture":
            self.set_posture_reference(self.config.posture)

    def set_friction(self, contact: str, mu: float) -> None:
        """mu of one contact (left_foot, right_foot, left_hand, right_hand); applied next tick."""
        self.set_parameter(f"friction.{check_contact(contact, tuple(self.contacts))}", mu)

    def set_contact_weights(self, weights: dict[str, float]) -> None:
        """Loading weight in [0, 1] per contact; contacts not named keep their weight."""
        contact_set.set_weights(self.contacts, weights)

    def set_contact_set(self, names, weights) -> None:
        """The motion manager's ContactSet: exactly these contacts, with these weights."""
        if len(names) != len(weights):
            raise ValueError(f"contact set: {len(names)} names but {len(weights)} weights")
        contact_set.set_weights(self.contacts, {**{c: 0.0 for c in self.contacts}, **dict(zip(names, weights))})

    def set_hand_wrench(self, hand: str, force, torque=(0.0, 0.0, 0.0), weight: float = 1.0) -> None:
        """Desired wrench of a hand in its palm frame (N, N m about the palm origin); weight 0 releases."""
        self.tasks[f"hand_wrench.{check_hand(hand)}"].set(force, torque, weight)

    def set_hand_task_weight(self, hand: str, scale: float) -> None:
        """Scale in [0, 1] of a hand contact's not-accelerating task weight (thesis 4.3.2:
        manipulation_multi_contact raises it while the hand is a support)."""
        scale = float(scale)
        if not (0.0 <= scale <= 1.0):
            raise ValueError(f"hand task weight must be in [0, 1], got {scale}")
        self.contacts[check_hand(hand)].task_scale = scale

    def _posture_array(self, posture) -> np.ndarray:
        """A posture name, a name->angle dict or a (38,) vector (rad) as a (38,) vector."""
        if isinstance(posture, (np.ndarray, list, tuple)):
            qr = np.asarray(posture, dtype=float)
            if qr.shape != (self.model.nj,) or not np.all(np.isfinite(qr)):
                raise ValueError(f"posture vector must have {self.model.nj} entries, all finite, got shape {qr.shape}")
            return qr.copy()
        return posture_vector(posture, self.model.joint_names)

    def set_posture_reference(self, posture) -> None:
        """Posture-task reference: a posture name, a name->angle dict or a (38,) vector (rad)."""
        self.tasks["posture"].set_reference(self._posture_array(posture))

    def move_posture(self, posture, t: float, duration: float) -> None:
        """Move the posture reference to `posture` (as set_posture_reference) by a minimum-jerk
        move over `duration` s from t (s)."""
        self.tasks["posture"].move_to(self._posture_array(posture), t, duration)

    def set_hand_pose(self, hand: str, position, rotation, t: float, duration: float) -> None:
        """Move a free hand's palm frame to (position (3,) m, rotation (3, 3)), world, over
        `duration` s from t (s), and hold it there (Cartesian teleop); its arm leaves the posture task."""
        hand = check_hand(hand)
        self.tasks[f"hand_pose.{hand}"].set(position, rotation, t, duration, self.model.contact_pose[hand])
        self.tasks["posture"].release(hand, 1.0)

    def release_hand_pose(self, hand: str, hold: bool = True) -> None:
        """No hand pose target: the arm goes back to the posture task, holding where it is (hold)
        or following the posture reference (e.g. one the motion manager sends with the release)."""
        hand = check_hand(hand)
        task = self.tasks[f"hand_pose.{hand}"]
        if task.move is not None:
            task.release()
            if hold:
                self.tasks["posture"].hold_group(hand, self.model.q[7:])
            else:
                self.tasks["posture"].release(hand, 0.0)

    def set_look_target(self, target, hold: bool = True) -> None:
        """Point the head at `target` (3,) m, world (the look task); None: the neck goes back to the
        posture task, holding where it is (hold) or following the posture reference."""
        task = self.tasks["look"]
        was = task.target is not None
        task.set(target)
        if target is not None:
            self.tasks["posture"].release(NECK, 1.0)
        elif was and hold:
            self.tasks["posture"].hold_group(NECK, self.model.q[7:])
        elif was:
            self.tasks["posture"].release(NECK, 0.0)

    def set_com_target(self, target, t: float, duration: float | None = None) -> None:
        """Move the CoM reference to `target` (m, world) by a minimum-jerk shift from now."""
        d = self.config.dcm.com_ramp_time if duration is None else float(duration)
        self.tasks["dcm"].move_to(target, t, d)

    def set_dcm_plan(self, plan, t: float) -> None:
        """Track a walk's DCM plan (escher_core.locomotion.dcm_plan.DcmPlan, in controller time,
        with its time-varying omega); None: hold the plan's CoM reference of time t (s) from now on."""
        self.tasks["dcm"].follow(plan, t)

    def set_swing_target(self, foot: str, sample) -> None:
        """Reference of a foot in the air (a locomotion.swing.SwingSample: sole frame, world) or
        None; it is tracked while the foot is not a contact (contact weight 0)."""
        self.tasks[f"swing_foot.{check_contact(foot, FEET, 'foot')}"].reference = sample

    def set_pelvis_yaw(self, yaw: float) -> None:
        """Pelvis orientation reference: upright at heading `yaw` (rad, world)."""
        self.tasks["pelvis_orientation"].set_yaw(yaw)

    @property
    def com_reference(self) -> np.ndarray:
        reference = self.tasks["dcm"].reference
        if reference is None:
            raise RuntimeError("controller is not active yet")
        return reference.target.copy()

    # ------------------------------------------------------------------ one tick
    def _context(self, t: float, layout: QpLayout) -> TaskContext:
        return TaskContext(self.model, layout, float(t), self.config, self.contacts)

    def activate(self, q, v, t: float) -> None:
        """Take over (from joint hold): every task takes the current state as its reference (the
        DCM task holds the current CoM, the pelvis task the pelvis upright at its current yaw)."""
        self.model.update(q, v)
        ctx = self._context(t, QpLayout(self.model.nv, contact_set.active(self.contacts)))
        for task in self.tasks.values():
            task.activate(ctx)
        self.active = True
        self._fail_count = 0

    def deactivate(self) -> None:
        """Back to joint hold: step() re-activates (new references) when called again."""
        self.active = False

    def _qp_for(self, contacts: tuple[str, ...]) -> WholeBodyQP:
        qp = self._qps.get(contacts)
        if qp is None:
            cfg, L = self.config, self.config.limits
            qp = WholeBodyQP(self.model, contacts,
                             lambda_qdd=cfg.weights.lambda_qdd, lambda_rho=cfg.weights.lambda_rho,
                             max_force={c: self.contacts[c].max_force for c in contacts},
                             joint_horizon=L.joint_horizon, qdd_max=L.qdd_max, max_violation=cfg.qp.max_violation,
                             max_iter=cfg.qp.max_iter, primal_tol=cfg.qp.eps_abs)
            self._qps[contacts] = qp
        return qp

    @property
    def qp(self) -> WholeBodyQP | None:
        """The QP of the last tick (benchmarks read its sizes and problem())."""
        return self._last_qp

    def step(self, q, v, t: float) -> ControllerResult:
        """One control tick at state (q, v) (model conventions) and time t (s)."""
        t0 = time.perf_counter()
        m = self.model
        if not self.active:
            self.activate(q, v, t)
        m.update(q, v)
        contacts = contact_set.active(self.contacts)
        if not contacts:
            return self._fallback(t0, "no contact is available: joint PD fallback", "no_contacts", np.inf)
        qp = self._last_qp = self._qp_for(contacts)
        ctx = self._context(t, qp.layout)
        terms = [term for task in self.tasks.values() if (term := task.term(ctx)) is not None]
        qp.build(terms, {c: self.contacts[c].mu for c in contacts}, {c: self.contacts[c].weight for c in contacts})
        sol = qp.solve()
        if not sol.ok:
            return self._fallback(t0, f"QP {sol.status}, constraint violation {sol.max_violation:.3g}: "
                                  "fallback", sol.status, sol.max_violation, sol.iterations)
        res = ControllerResult(np.clip(sol.tau, -m.effort_limits, m.effort_limits), True, False, sol.status, "ok",
                               0.0, sol.max_violation, sol.iterations, sol.x[:m.nv], list(contacts))
        for c in contacts:
            contact = self.contacts[c]
            res.wrenches[c] = w = sol.x[qp.layout.wrench(c)]
            res.world_forces[c] = m.contact_pose[c][1] @ w[:3]
            res.friction[c] = contact.mu
            res.wrench_maps[c] = contact.local_map()
        self._fill_state(res)
        self._last_tau = res.tau
        self._fail_count = 0
        res.solve_time = time.perf_counter() - t0
        return res

    def _fill_state(self, res: ControllerResult) -> None:
        m, dcm_task = self.model, self.tasks["dcm"]
        res.com, res.vcom = m.com.copy(), m.vcom.copy()
        if dcm_task.reference is not None:
            res.dcm = lip.dcm(m.com, m.vcom, dcm_task.omega)
            res.dcm_ref = dcm_task.xi_ref.copy()
            res.vrp = dcm_task.r_vrp.copy()
            res.com_ref, res.vrp_ref = dcm_task.c_ref.copy(), dcm_task.vrp_ref.copy()

    # ------------------------------------------------------------------ joint PD (hold, fallback)
    def _joint_pd(self, q, v) -> np.ndarray:
        """PD to the posture reference plus the joint rows of g(q), clamped (N m)."""
        m, fb = self.model, self.config.fallback
        g = m.gravity_torques(q)[6:]
        return np.clip(fb.kp * (self.q_posture - q[7:]) - fb.kd * v[6:] + g, -m.effort_limits, m.effort_limits)

    def hold_command(self, q, v) -> ControllerResult:
        """Joint hold while inactive: PD to the posture reference plus the joint rows of g(q)."""
        t0 = time.perf_counter()
        q, v = self.model.check_state(q, v)
        res = ControllerResult(self._joint_pd(q, v), False, False, "inactive", "joint hold (controller inactive)",
                               time.perf_counter() - t0, 0.0)
        res.com = self.model.com_position(q)
        return res

    def _fallback(self, t0: float, why: str, status: str, violation: float, iterations: int = 0) -> ControllerResult:
        fb = self.config.fallback
        self._fail_count += 1
        if self._last_tau is not None and self._fail_count <= fb.hold_ticks:
            tau = self._last_tau.copy()
            msg = f"{why} (repeating the previous command, {self._fail_count} ticks)"
        else:
            tau = self._joint_pd(self.model.q, self.model.v)
            msg = f"{why} (joint PD with gravity compensation)"
        res = ControllerResult(tau, self.active, True, status, msg, 0.0, violation, iterations)
        self._fill_state(res)
        res.solve_time = time.perf_counter() - t0
        return res
