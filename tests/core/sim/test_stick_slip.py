"""Stick-slip friction in PyBullet (escher_core.sim.stick_slip): a box on a plane pushed by a slowly
rising tangential force sticks until mu_s * F_N (within 0.5%) and then slides at mu_k * F_N (2%)."""
import math

import numpy as np
import pybullet as p
import pytest

from escher_core.sim.stick_slip import StickSlipContact

G = 9.81
DT = 1e-3


def _world(mass=2.0, mu_s=0.5, mu_k=0.3, box_first=False):
    """A box on the ground; box_first: the box is created (registered in Bullet) first."""
    c = p.connect(p.DIRECT)
    p.setGravity(0, 0, -G, physicsClientId=c)
    p.setTimeStep(DT, physicsClientId=c)

    def make_ground():
        return p.createMultiBody(0, p.createCollisionShape(p.GEOM_BOX, halfExtents=[3, 3, 0.05],
                                                           physicsClientId=c),
                                 basePosition=[0, 0, -0.05], physicsClientId=c)

    def make_box():
        return p.createMultiBody(mass, p.createCollisionShape(
            p.GEOM_BOX, halfExtents=[0.1, 0.1, 0.05], physicsClientId=c),
            basePosition=[0, 0, 0.05], physicsClientId=c)

    if box_first:
        box, ground = make_box(), make_ground()
    else:
        ground, box = make_ground(), make_box()
    p.changeDynamics(ground, -1, lateralFriction=0.8, physicsClientId=c)   # any B coefficient
    contact = StickSlipContact(c, box, -1, ground, -1, mu_s=mu_s, mu_k=mu_k)
    for _ in range(300):
        contact.update()
        p.stepSimulation(physicsClientId=c)
    return c, box, contact


def _push(c, box, contact, force):
    contact.update()
    pos, _ = p.getBasePositionAndOrientation(box, physicsClientId=c)
    p.applyExternalForce(box, -1, list(force), pos, p.WORLD_FRAME, physicsClientId=c)
    p.stepSimulation(physicsClientId=c)


@pytest.mark.parametrize("angle, box_first", [(0.0, False), (math.pi / 4, True), (0.3, False)])
def test_sticks_until_mu_s_then_slides_at_mu_k(angle, box_first):
    mass, mu_s, mu_k = 2.0, 0.5, 0.3
    c, box, contact = _world(mass, mu_s, mu_k, box_first)
    try:
        d = np.array([math.cos(angle), math.sin(angle), 0.0])
        limit = mu_s * mass * G
        rate = 0.5  # N/s, slowly rising tangential force
        f, max_friction, f_at_slip = 0.9 * limit, 0.0, None
        while f < 1.1 * limit:
            _push(c, box, contact, f * d)
            contact.update()
            if contact.sliding:
                f_at_slip = f
                break
            max_friction = max(max_friction, float(np.linalg.norm(contact.friction_force)))
            if f > 0.95 * limit:   # static friction balances the push (the friction on A opposes it)
                assert contact.friction_force @ d == pytest.approx(-f, rel=1e-3)
            f += rate * DT
        assert f_at_slip is not None, "the box never slipped"
        fn = contact.normal_force
        assert fn == pytest.approx(mass * G, rel=1e-3)
        # stick limit: the largest static friction force and the push at slip onset equal mu_s F_N
        assert max_friction == pytest.approx(limit, rel=0.001)
        assert f_at_slip == pytest.approx(limit, rel=0.002)
        # keep pushing at the slip force: the friction drops to mu_k F_N, opposing the motion
        kinetic = []
        for _ in range(300):
            _push(c, box, contact, f_at_slip * d)
            contact.update()
            assert contact.sliding
            kinetic.append(contact.friction_force.copy())
        ft = np.mean(kinetic[100:], axis=0)
        assert np.linalg.norm(ft) == pytest.approx(mu_k * mass * G, rel=0.02)
        assert ft @ d < 0.0 and abs(ft @ d) == pytest.approx(np.linalg.norm(ft), rel=1e-3)
        # the slip velocity is the box's velocity, along the push, (F - mu_k F_N) / m accelerating
        v, _ = p.getBaseVelocity(box, physicsClientId=c)
        assert np.allclose(contact.slip_velocity, v, atol=1e-3)
        assert contact.slip_velocity @ d == pytest.approx(
            (f_at_slip - mu_k * mass * G) / mass * 0.3, rel=0.05)
        # released, the box stops and sticks again
        for _ in range(1000):
            _push(c, box, contact, [0.0, 0.0, 0.0])
        contact.update()
        assert not contact.sliding and contact.slip_events == 1
        assert np.linalg.norm(contact.slip_velocity) < 1e-5
    finally:
        p.disconnect(c)


@pytest.mark.parametrize("box_first", [False, True])
def test_true_contact_wrench_balances_the_load_at_rest(box_first):
    c, box, contact = _world(mass=3.0, box_first=box_first)
    try:
        contact.update()
        pos, _ = p.getBasePositionAndOrientation(box, physicsClientId=c)
        force, torque = contact.wrench_on_a(pos)
        assert np.allclose(force, [0.0, 0.0, 3.0 * G], atol=1e-3 * 3.0 * G)
        assert np.linalg.norm(torque) < 1e-3
        assert np.allclose(contact.normal, [0, 0, 1], atol=1e-6)
        assert contact.in_contact and not contact.sliding
        # a steady 4 N push in +y (below mu_s m g = 14.7 N): the ground holds the box with -4 N
        for _ in range(200):
            _push(c, box, contact, [0.0, 4.0, 0.0])
        contact.update()
        pos, _ = p.getBasePositionAndOrientation(box, physicsClientId=c)
        force, torque = contact.wrench_on_a(pos)
        assert np.allclose(force, [0.0, -4.0, 3.0 * G], atol=1e-3 * 3.0 * G)
        # the push acts through the centre of mass: in equilibrium the contact wrench has no
        # moment about it (the normal forces shift forward to balance the friction's moment) ...
        assert np.linalg.norm(torque) < 2e-3
        # ... and about the sole centre 0.05 m below: (0, 0, 0.05) x (0, -4, m g) = (0.2, 0, 0)
        _, torque = contact.wrench_on_a(np.asarray(pos) - [0.0, 0.0, 0.05])
        assert torque == pytest.approx([0.2, 0.0, 0.0], abs=2e-3)
    finally:
        p.disconnect(c)


@pytest.mark.parametrize("kwargs, word", [
    (dict(mu_s=0.3, mu_k=0.5), "mu_k"),
    (dict(mu_s=float("nan"), mu_k=0.1), "mu_s"),
    (dict(mu_s=0.5, mu_k=-0.1), "mu_k"),
    (dict(mu_s=0.5, mu_k=0.3, slip_speed=float("inf")), "slip_speed"),
])
def test_bad_coefficients_raise_naming_the_argument(kwargs, word):
    c = p.connect(p.DIRECT)
    try:
        a = p.createMultiBody(1.0, p.createCollisionShape(p.GEOM_SPHERE, radius=0.1,
                                                          physicsClientId=c), physicsClientId=c)
        b = p.createMultiBody(0.0, p.createCollisionShape(p.GEOM_SPHERE, radius=0.1,
                                                          physicsClientId=c), physicsClientId=c)
        with pytest.raises(ValueError, match=word):
            StickSlipContact(c, a, -1, b, -1, **kwargs)
        with pytest.raises(ValueError, match="link_a"):
            StickSlipContact(c, a, 3, b, -1, mu_s=0.5, mu_k=0.3)
    finally:
        p.disconnect(c)
