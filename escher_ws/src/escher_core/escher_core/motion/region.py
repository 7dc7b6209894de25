"""The motion manager's support region: the static-equilibrium CoM region (thesis 5.1, 5.5;
escher_core.support) of the contacts that hold the robot now, with the controller's friction and
force limits, recomputed only when one of them changes. No rclpy.

It is fed with
- the controller's parameters friction.<contact>, limits.hand_max_force and limits.foot_max_force
  (`set_controller_parameter`; the controller's definition-file defaults until then);
- at each check, the support contacts {contact: (its own largest normal force N or None, its mu
  or None for the controller's)} (`support_contacts`: a hand is loaded to its normal-force target
  and no further, and counts as frictionless while a friction probe slides it);
- the contact frames of the state estimate {contact: (position (3,), rotation (3, 3))}, world, m.

A check runs at most `rate` times per s of sim time (never per tick); it recomputes when the set,
a friction or a limit changed, or a contact frame moved more than the tolerances since the region
was computed (about 2.5 ms of CPU for two feet and a hand, tools/bench_support_region.py).
The controller caps each contact's sum of rho (its inner pyramid's coefficients, at full loading
weight); every basis vector's normal component is 1 / sqrt(1 + mu^2), so that cap is
F_N <= limit / sqrt(1 + mu^2).
"""
from __future__ import annotations

import math

import numpy as np

from escher_core.model.names import CONTACTS, FEET, HANDS
from escher_core.motion.loading import DELOADING, RELEASED
from escher_core.motion.signals import MotionOutput
from escher_core.support.polygon import ConvexPolygon
from escher_core.support import SupportContact, SupportRegion, support_region
from escher_core.support.body import SupportBody, escher_body

FRICTION = "friction."                               # + contact: the controller's mu of that contact
LIMITS = {"limits.hand_max_force": HANDS, "limits.foot_max_force": FEET}   # N, sum of rho per contact


def controller_parameter_names() -> tuple[str, ...]:
    """The controller parameters the region depends on (what the motion manager watches)."""
    return tuple(FRICTION + c for c in CONTACTS) + tuple(LIMITS)


def controller_defaults() -> dict[str, float]:
    """Their defaults, from the controller's parameter file (config/momentum_controller.yaml)."""
    from escher_core.control.config import ControllerConfig
    flat = ControllerConfig.load().flat()
    return {name: float(flat[name]) for name in controller_parameter_names()}


def support_contacts(out: MotionOutput) -> dict[str, tuple[float | None, float | None]]:
    """The contacts holding the robot, each with (its own largest normal force N, None: only the
    controller's limit; its mu, None: the controller's): the controller's contact set (loading
    weight > 0) without deloading hands, a loaded hand at most at its normal-force target and
    frictionless (mu 0) while the slip safeguard is suspended (a friction probe slides it on
    purpose, with the controller's mu raised to let it); in joint hold the feet; none after a fall."""
    if out.behavior == "fall":
        return {}
    if not out.controller_active:
        return {f: (None, None) for f in FEET}
    support = {}
    for name, weight in out.contacts.items():
        hand = out.hands.get(name)
        if weight <= 0.0:
            continue
        if hand is None:
            support[name] = (None, None)
        elif hand.phase not in (DELOADING, RELEASED) and hand.target_force > 0.0:
            support[name] = (float(hand.target_force), 0.0 if out.slip_safeguard_suspended else None)
    return support


def _number(name: str, value, minimum: float, strict: bool) -> float:
    ok = isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool) \
        and math.isfinite(float(value)) and (float(value) > minimum if strict else float(value) >= minimum)
    if not ok:
        raise ValueError(f"{name} must be a finite number {'>' if strict else '>='} {minimum:g}, got {value!r}")
    return float(value)


class SupportTracker:
    """The current region (`region`, `polygon`, `version` counting its changes, `t` the sim time
    it was computed at) and the distances of points to it."""

    def __init__(self, body: SupportBody | None = None, rate: float = 50.0, position_tolerance: float = 0.005,
                 angle_tolerance: float = 0.02, controller: dict | None = None):
        self._body = body                      # None: ESCHER's, read when first needed
        self.period = 1.0 / _number("support region rate", rate, 0.0, True)
        self.position_tolerance = _number("position tolerance", position_tolerance, 0.0, False)
        self.angle_tolerance = _number("angle tolerance", angle_tolerance, 0.0, False)
        self.mu: dict[str, float] = {}
        self.max_force: dict[str, float] = {}
        for name, value in (controller_defaults() if controller is None else controller).items():
            self.set_controller_parameter(name, value)
        self.region: SupportRegion | None = None
        self.polygon: ConvexPolygon | None = None
        self.height = 0.0                      # m, z of the lowest support contact (where to draw it)
        self.version = 0
        self.t: float | None = None
        self.message = "no support region yet"
        self._key = None
        self._frames: dict = {}
        self._next_check = -math.inf

    @property
    def body(self) -> SupportBody:
        if self._body is None:
            self._body = escher_body()
        return self._body

    def set_controller_parameter(self, name: str, value) -> bool:
        """One of the controller's parameters; False for one the region does not depend on,
        ValueError (nothing changed) for a bad value. Used from the next check on."""
        if name.startswith(FRICTION) and name[len(FRICTION):] in CONTACTS:
            self.mu[name[len(FRICTION):]] = _number(name, value, 0.0, False)
            return True
        if name in LIMITS:
            limit = _number(name, value, 0.0, True)
            for contact in LIMITS[name]:
                self.max_force[contact] = limit
            return True
        return False

    def due(self, t: float) -> bool:
        """Whether a check is due at sim time t (s): 1 / rate after the last one, or time went back."""
        return t >= self._next_check or (self.t is not None and t < self.t)

    def update(self, t: float, support: dict, frames: dict | None) -> bool:
        """A check at sim time t (call it when due(t)); True when the region changed."""
        self._next_check = t + self.period
        key = tuple((c, *support[c], self.mu[c], self.max_force[c]) for c in sorted(support))
        if support and (frames is None or any(c not in frames for c in support)):
            return False                       # no contact frames yet: keep what there is
        if key == self._key and not self._moved(support, frames):
            return False
        self._key, self.t, self.version = key, t, self.version + 1
        self._frames = {c: (np.array(frames[c][0], dtype=float), np.array(frames[c][1], dtype=float))
                        for c in support}
        self.region, self.polygon = None, None
        if not support:
            self.message = "no support contacts"
            return True
        try:
            contacts = []
            for c, (p, r) in self._frames.items():
                own_force, own_mu = support[c]
                mu = self.mu[c] if own_mu is None else own_mu
                contacts.append(SupportContact(c, p, r, self.body.half_extents[c], mu,
                                               self._normal_limit(c, mu, own_force)))
        except ValueError as err:
            self.message = f"no support region: {err}"
            return True
        try:
            self.region = support_region(contacts, self.body.mass, "inner", gravity=self.body.gravity)
        except RuntimeError as err:        # the LP solver gave up: no region, tried again next check
            self._key, self.message = None, f"no support region: {err}"
            return True
        self.height = min(float(p[2]) for p, _ in self._frames.values())
        if self.region.feasible:
            self.polygon = ConvexPolygon(self.region.vertices)
        self.message = self.region.message or (f"{self.region.area_m2:.4f} m^2 over "
                                               f"{', '.join(sorted(support))}")
        return True

    def _normal_limit(self, contact: str, mu: float, own: float | None) -> float:
        """N: the controller's cap on sum(rho) as a normal force, and the contact's own limit."""
        cap = self.max_force[contact] / math.sqrt(1.0 + mu ** 2)
        return cap if own is None else min(cap, own)

    def _moved(self, support: dict, frames: dict) -> bool:
        for c in support:
            p, r = self._frames[c]
            if np.abs(np.asarray(frames[c][0]) - p).max() > self.position_tolerance or \
                    np.abs(np.asarray(frames[c][1]) - r).max() > self.angle_tolerance:
                return True
        return False

    def distance(self, point) -> float | None:
        """Signed distance (m, > 0 inside) of a point's ground projection to the region; None
        before a region exists, -inf for an empty one (no static equilibrium), +inf unbounded."""
        if point is None:
            return None
        if self.polygon is not None:
            return self.polygon.signed_distance(point)
        if self.region is None:
            return -math.inf if self._key == () else None
        return math.inf if self.region.status == "unbounded" else -math.inf
