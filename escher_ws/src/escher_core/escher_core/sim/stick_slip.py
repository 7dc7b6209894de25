"""Stick-slip (static/kinetic) friction for one contact pair in PyBullet.

API (stable; the ESCHER world and the three-link scenario call it every physics step)::

    from escher_core.sim.stick_slip import StickSlipContact

    contact = StickSlipContact(client, body_a, link_a, body_b, link_b, mu_s=0.5, mu_k=0.3)
    while running:
        contact.update()          # before each p.stepSimulation(physicsClientId=client)
        p.stepSimulation(physicsClientId=client)

    contact.sliding          # bool: True while the pair slides (friction mu_k), False sticking (mu_s)
    contact.in_contact       # bool: (body_a, link_a) and (body_b, link_b) touch with a normal force > 0
    contact.slip_velocity    # np.ndarray (3,), m/s, world frame: tangential velocity of A relative to B
    contact.normal           # np.ndarray (3,), world unit normal, from B into A
    contact.normal_force     # float, N, F_N >= 0 (sum over contact points)
    contact.friction_force   # np.ndarray (3,), N, world: tangential force that B exerts on A
    contact.force_on_a       # np.ndarray (3,), N, world: total force B exerts on A (normal + friction)
    contact.wrench_on_a(point)  # (force, torque) N, N*m, world: wrench B exerts on A about `point`
    contact.mu               # float: the coefficient currently in effect (mu_s or mu_k)
    contact.slip_events      # int: number of stick->slip transitions so far

Arguments: `client` the PyBullet physics client id; `link_a`/`link_b` are link indices (-1 = base).
`mu_s >= mu_k >= 0` (ValueError otherwise, naming the argument). Optional keywords: `slip_speed`
(m/s, default 1e-3: a sticking pair faster than it starts sliding), `stick_speed` (m/s, default 1e-5:
a sliding pair slower than it sticks again; a sticking pair whose friction is on the Coulomb limit and
that moves faster than it also starts sliding), `configure` (default True: call `configure_engine` on
the client), `num_solver_iterations` (default 200).

How it works.  PyBullet has one friction coefficient per link, and Bullet combines the two links of a
contact by the product mu = mu_a * mu_b.  `update()` reads the contact points of the last step, decides
stick or slip, and sets link A's `lateralFriction` to mu / mu_b (mu_b = link B's coefficient, read once at
construction), so the pair gets exactly mu_s while sticking and mu_k while sliding; link A's friction with
other bodies scales by the same factor, so make A the link that touches only B (palm, end effector).
While sticking, Bullet's contact solver itself holds the pair until the tangential load reaches
mu_s * F_N, so the stick limit is the solver's Coulomb limit; the switch to mu_k when the pair starts to
move gives the stick-slip drop.

Engine settings (`configure_engine(client)`, checked in tests/core/sim/test_stick_slip.py): the
friction cone, not Bullet's per-axis box (`enableConeFriction=1`; the box allows 1.42 mu_s F_N along
a diagonal), and no early exit of the solver (`solverResidualThreshold=0`, 200 iterations; with the
default threshold a sticking box creeps at ~1 mm/s and slips at 0.2-0.3% off the limit). Measured
with these settings (box on a plane, push rising at 0.5 N/s, three push directions): largest static
friction = mu_s F_N to 0.012%, push at slip onset = mu_s F_N to 0.03%, kinetic friction = mu_k F_N to 0.001%.
"""
from __future__ import annotations

import math

import numpy as np
import pybullet as p

from escher_core.rotations import cross

# Engine defaults that make Bullet's Coulomb limit exact (measured in
# tests/core/sim/test_stick_slip.py): the implicit friction cone (not the per-axis box that allows
# sqrt(2) mu along a diagonal), and no early exit of the iterative solver (the default residual
# threshold stops it while a sticking contact still creeps at ~1 mm/s with 1% of the friction force unresolved).
DEFAULT_SOLVER_ITERATIONS = 200
# a sticking contact counts as saturated when |F_t| >= (1 - this) * mu_s * F_N
SATURATION_TOLERANCE = 1e-4


def configure_engine(client: int, num_solver_iterations: int = DEFAULT_SOLVER_ITERATIONS) -> None:
    """Set the PyBullet options the stick limit relies on: cone friction, full solver iterations."""
    if int(num_solver_iterations) < 1:
        raise ValueError(f"num_solver_iterations must be >= 1, got {num_solver_iterations!r}")
    p.setPhysicsEngineParameter(enableConeFriction=1, solverResidualThreshold=0.0,
                                numSolverIterations=int(num_solver_iterations),
                                physicsClientId=client)


def _finite_nonneg(name: str, value: float) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(value) or value < 0.0:
        raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
    return value


class StickSlipContact:
    """Static/kinetic (mu_s/mu_k) Coulomb friction between link A and link B (see module docstring)."""

    def __init__(self, client: int, body_a: int, link_a: int, body_b: int, link_b: int,
                 mu_s: float, mu_k: float, *, slip_speed: float = 1e-3, stick_speed: float = 1e-5,
                 configure: bool = True,
                 num_solver_iterations: int = DEFAULT_SOLVER_ITERATIONS) -> None:
        self.mu_s = _finite_nonneg("mu_s", mu_s)
        self.mu_k = _finite_nonneg("mu_k", mu_k)
        if self.mu_k > self.mu_s:
            raise ValueError(f"mu_k ({self.mu_k}) must not exceed mu_s ({self.mu_s})")
        self.slip_speed = _finite_nonneg("slip_speed", slip_speed)
        self.stick_speed = _finite_nonneg("stick_speed", stick_speed)
        if self.stick_speed > self.slip_speed:
            raise ValueError(f"stick_speed ({self.stick_speed}) must not exceed slip_speed "
                             f"({self.slip_speed})")
        self.client, self.body_a, self.link_a = int(client), int(body_a), int(link_a)
        self.body_b, self.link_b = int(body_b), int(link_b)
        for name, body, link in (("A", self.body_a, self.link_a), ("B", self.body_b, self.link_b)):
            n = p.getNumJoints(body, physicsClientId=self.client)
            if not -1 <= link < n:
                raise ValueError(f"link_{name.lower()}={link} is not a link of body {body} "
                                 f"(accepted: -1..{n - 1})")
        if configure:
            configure_engine(self.client, num_solver_iterations)
        # Bullet combines the pair's coefficients as mu_a * mu_b; B's stays as it is.
        self._mu_b = float(p.getDynamicsInfo(self.body_b, self.link_b,
                                             physicsClientId=self.client)[1])
        if self._mu_b <= 0.0:
            raise ValueError(f"link B's lateralFriction must be > 0 to combine with, got {self._mu_b}")
        # PyBullet reports the lateral friction of a contact point as the force on the body of the
        # pair that Bullet registered first (the lower unique id), whatever the query order; the
        # sign is checked against the slip direction while sliding (friction opposes slip).
        self._friction_sign = 1.0 if self.body_a < self.body_b else -1.0
        self.sliding = False
        self.slip_events = 0
        self.in_contact = False
        self.slip_velocity = np.zeros(3)
        self.normal = np.zeros(3)
        self.normal_force = 0.0
        self.friction_force = np.zeros(3)
        self.force_on_a = np.zeros(3)
        self._points: list[tuple[np.ndarray, np.ndarray]] = []  # (point, force on A), world
        self._applied_mu = None
        self._apply(self.mu_s)

    @property
    def mu(self) -> float:
        return self.mu_k if self.sliding else self.mu_s

    def _apply(self, mu: float) -> None:
        if mu != self._applied_mu:
            p.changeDynamics(self.body_a, self.link_a, lateralFriction=mu / self._mu_b,
                             physicsClientId=self.client)
            self._applied_mu = mu

    def _point_velocity(self, body: int, link: int, point: np.ndarray) -> np.ndarray:
        """World velocity (m/s) of the material point of (body, link) at `point`."""
        c = self.client
        if link == -1:
            com, _ = p.getBasePositionAndOrientation(body, physicsClientId=c)
            v, w = p.getBaseVelocity(body, physicsClientId=c)
        else:
            s = p.getLinkState(body, link, computeLinkVelocity=1, physicsClientId=c)
            com, v, w = s[0], s[6], s[7]
        return np.asarray(v) + cross(w, point - np.asarray(com))

    def update(self) -> None:
        """Read the last step's contact, update stick/slip, set the coefficient for the next step."""
        cps = p.getContactPoints(bodyA=self.body_a, bodyB=self.body_b, linkIndexA=self.link_a,
                                 linkIndexB=self.link_b, physicsClientId=self.client)
        self._points = []
        fn_sum, normal_sum, fric, point_sum = 0.0, np.zeros(3), np.zeros(3), np.zeros(3)
        for cp in cps:
            n = np.asarray(cp[7])             # contact normal on B, from B towards A
            point = 0.5 * (np.asarray(cp[5]) + np.asarray(cp[6]))
            fn = float(cp[9])
            ft = self._friction_sign * (cp[10] * np.asarray(cp[11]) + cp[12] * np.asarray(cp[13]))
            self._points.append((point, fn * n + ft))
            fn_sum += fn
            normal_sum += n * max(fn, 1e-12)
            point_sum += point * max(fn, 1e-12)
            fric += ft
        # touching points that carry no force (inside Bullet's contact margin) are not a contact
        self.in_contact = fn_sum > 0.0
        if not self.in_contact:
            self.normal, self.normal_force = np.zeros(3), 0.0
            self.friction_force, self.force_on_a = np.zeros(3), np.zeros(3)
            self.slip_velocity = np.zeros(3)
            self.sliding = False
            self._apply(self.mu_s)
            return
        n = normal_sum / np.linalg.norm(normal_sum)
        point = point_sum / sum(max(float(cp[9]), 1e-12) for cp in cps)
        self.normal, self.normal_force = n, fn_sum
        self.friction_force = fric - (fric @ n) * n
        self.force_on_a = fn_sum * n + self.friction_force
        v_rel = (self._point_velocity(self.body_a, self.link_a, point)
                 - self._point_velocity(self.body_b, self.link_b, point))
        self.slip_velocity = v_rel - (v_rel @ n) * n
        speed = float(np.linalg.norm(self.slip_velocity))
        if self.sliding and speed > self.slip_speed and \
                self.friction_force @ self.slip_velocity > 0.1 * speed * np.linalg.norm(fric):
            self._friction_sign = -self._friction_sign      # friction must oppose the slip of A
            self.friction_force = -self.friction_force
            self.force_on_a = fn_sum * n + self.friction_force
            self._points = [(q, f - 2.0 * (f - (f @ n) * n)) for q, f in self._points]
        # stick -> slip: moving faster than slip_speed, or creeping with the friction on the
        # Coulomb limit |F_t| = mu_s F_N (the solver saturates it exactly once the load exceeds it)
        saturated = (np.linalg.norm(self.friction_force)
                     >= (1.0 - SATURATION_TOLERANCE) * self.mu_s * fn_sum)
        if not self.sliding and (speed > self.slip_speed
                                 or (saturated and speed > self.stick_speed)):
            self.sliding = True
            self.slip_events += 1
        elif self.sliding and speed < self.stick_speed:
            self.sliding = False
        self._apply(self.mu)

    def wrench_on_a(self, point) -> tuple[np.ndarray, np.ndarray]:
        """True contact wrench (N, N*m, world) that B exerts on A, torque taken about `point` (m)."""
        point = np.asarray(point, dtype=float)
        force, torque = np.zeros(3), np.zeros(3)
        for q, f in self._points:
            force += f
            torque += cross(q - point, f)
        return force, torque
