"""The DCM / VRP / CoM reference of a walk (escher_core.locomotion.dcm_plan, height, gait)."""
import math

import numpy as np
import pytest

from escher_core.locomotion.dcm_plan import plan_dcm
from escher_core.locomotion.footsteps import Footstep, LATERAL_SIGN, Pose2D, Stance, StepLimits
from escher_core.locomotion.gait import GaitParams, WalkPlan
from escher_core.locomotion.height import GRAVITY, HeightPlan, HeightSegment, omega_profile
from escher_core.locomotion.planner import plan_footsteps

LIMITS = StepLimits()
COM0 = np.array([-0.02, 0.003, 1.0])      # m: the standing robot's CoM, 2 cm behind the soles


def _stance():
    f = Pose2D(0.0, 0.0, 0.0)
    return Stance({s: Footstep.at(s, f.offset(LATERAL_SIGN[s] * 0.1)) for s in ("left", "right")})


@pytest.fixture(scope="module", params=[Pose2D(2.0, 0.0, 0.0), Pose2D(0.3, 0.2, math.pi / 2)],
                ids=["forward", "turn"])
def walk(request):
    steps = plan_footsteps(request.param, _stance(), LIMITS)
    return WalkPlan.build(steps, _stance(), COM0, LIMITS, GaitParams())


def test_dcm_rate_is_the_derivative_of_the_dcm(walk):
    """xi_dot of the closed form: integrating xi_dot = sigma (xi - vrp) forward with the plan's VRP
    and omega from any sample reproduces the plan's DCM over the next 0.3 s (eq. 3.5; the dynamics
    are unstable, so every 0.1 s a fresh start)."""
    d = walk.dcm
    xi, vrp, w, wd = d.column("xi"), d.column("vrp"), d.column("omega"), d.column("omega_dot")
    sigma = w - wd / w
    err = 0.0
    for k0 in range(0, len(xi) - 300, 100):
        x = xi[k0].copy()
        for k in range(k0, k0 + 300):        # Heun's method, dt = 1 ms
            f0 = sigma[k] * (x - vrp[k])
            xp = x + d.dt * f0
            x = x + 0.5 * d.dt * (f0 + sigma[k + 1] * (xp - vrp[k + 1]))
            err = max(err, np.linalg.norm(x - xi[k + 1]))
    assert err < 1e-4, f"forward-integrated DCM leaves the plan by {err:.2e} m"
    num = np.gradient(xi, d.dt, axis=0)[1:-1]
    assert np.max(np.abs(num - d.column("xi_dot")[1:-1])) < 0.02     # m/s; continuous (no jumps)


def test_com_obeys_the_vrp_dynamics(walk):
    """The CoM starts at rest, and x_dd = (omega^2 - omega_dot)(x - vrp) (eq. 3.4) integrated with
    the plan's VRP from any sample stays on the plan's CoM over the next 0.3 s."""
    d = walk.dcm
    vrp, w, wd, com, cv = (d.column(c) for c in ("vrp", "omega", "omega_dot", "com", "com_v"))
    np.testing.assert_allclose(cv[0], 0.0, atol=1e-9)
    np.testing.assert_allclose(com[0], COM0, atol=1e-9)
    err = 0.0
    for k0 in range(0, len(com) - 300, 100):
        x, v = com[k0].copy(), cv[k0].copy()
        for k in range(k0, k0 + 300):        # velocity Verlet, dt = 1 ms
            a0 = (w[k] ** 2 - wd[k]) * (x - vrp[k])
            x = x + d.dt * v + 0.5 * d.dt**2 * a0
            a1 = (w[k + 1] ** 2 - wd[k + 1]) * (x - vrp[k + 1])
            v = v + 0.5 * d.dt * (a0 + a1)
            err = max(err, np.linalg.norm(x - com[k + 1]))
    assert err < 1e-4, f"CoM under the VRP dynamics leaves the plan by {err:.2e} m"
    np.testing.assert_allclose(np.gradient(com, d.dt, axis=0)[1:-1], d.column("com_v")[1:-1], atol=1e-3)


def test_walk_ends_at_rest_over_the_final_stance(walk):
    d = walk.dcm
    final = walk.final_stance.frame
    offset = _stance().frame.relative(Pose2D(COM0[0], COM0[1], 0.0))
    want = final.compose(Pose2D(offset.x, offset.y, 0.0))
    end = d.sample(walk.duration)
    np.testing.assert_allclose(end.xi[:2], [want.x, want.y], atol=1e-9)
    np.testing.assert_allclose(end.xi_dot, 0.0, atol=1e-9)
    tail = d.sample(d.t_last)
    np.testing.assert_allclose(tail.com, [want.x, want.y, COM0[2]], atol=2e-3)
    assert np.linalg.norm(tail.com_v) < 0.01


def _support(walk, t):
    """The sole rectangles (world corners) of the feet planned on the ground at t."""
    feet = []
    k = walk.swinging(t)
    idx = max(0, min(walk.step_index(t), len(walk.steps) - 1))
    stance = walk.stances[idx + 1] if (k is None and walk.step_index(t) >= 0) else walk.stances[max(idx, 0)]
    if walk.step_index(t) < 0:
        stance = walk.stances[0]
    for side, f in stance.feet.items():
        if k is not None and walk.steps[k].side == side:
            continue
        c, s = math.cos(f.yaw), math.sin(f.yaw)
        local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [LIMITS.foot_length / 2, LIMITS.foot_width / 2]
        feet.append(local @ np.array([[c, s], [-s, c]]) + [f.x, f.y])
    return np.vstack(feet)


def _inside(p, pts):
    from scipy.spatial import ConvexHull

    h = ConvexHull(pts)
    return np.all(h.equations[:, :2] @ p + h.equations[:, 2] <= 1e-6)


def test_ecmp_stays_in_the_planned_support(walk):
    """The eCMP (the VRP projected along the contact force onto the ground) lies in the support
    polygon of the feet planned on the ground: the stance sole in single support, the hull of both
    soles in double support."""
    d = walk.dcm
    g = np.array([0.0, 0.0, GRAVITY])
    for t in np.arange(0.0, walk.duration, 0.01):
        s = d.sample(t)
        f = (s.omega**2 - s.omega_dot) * (s.com - s.vrp)          # contact force / m, minus gravity
        f = f + g
        lam = (s.com[2] - 0.0) / f[2]
        cmp_xy = s.com[:2] - lam * f[:2]
        assert _inside(cmp_xy, _support(walk, t)), f"eCMP {cmp_xy} outside the support at t={t:.2f}"


def test_omega_varies_with_the_com_height():
    """Riccati equation of the time-varying DCM (height.py): omega_dot = omega^2 - (z_dd + g)/(z - z_g);
    constant height gives the pendulum's sqrt(g / dz)."""
    t = np.arange(0.0, 4.0, 1e-3)
    flat = HeightPlan(1.0)
    w, wd = omega_profile(t, flat, 0.0)
    np.testing.assert_allclose(w, math.sqrt(GRAVITY / 1.0), rtol=1e-12)
    np.testing.assert_allclose(wd, 0.0, atol=1e-9)
    dip = HeightPlan(1.0, [HeightSegment(0.5, 1.0, 1.0, 0.9), HeightSegment(2.5, 3.0, 0.9, 1.0)])
    w, wd = omega_profile(t, dip, 0.0)
    z, _, zdd = dip(t)
    smooth = np.ones(t.size, bool)                 # central differences, away from the segment ends
    for edge in (0.5, 1.0, 2.5, 3.0):
        smooth[np.abs(t - edge) < 3e-3] = False
    smooth[[0, -1]] = False
    np.testing.assert_allclose(np.gradient(w, 1e-3)[smooth], (w**2 - (zdd + GRAVITY) / z)[smooth], atol=1e-3)
    np.testing.assert_allclose(wd, w**2 - (zdd + GRAVITY) / z, atol=1e-12)
    # between the changes omega settles to the lower height's pendulum value (the backward
    # integration anticipates a change by about 1 / (2 omega) s)
    assert w[1750] == pytest.approx(math.sqrt(GRAVITY / 0.9), rel=1e-3)
    assert np.ptp(w) > 0.1


def test_walk_plan_omega_is_time_varying(walk):
    w = walk.dcm.column("omega")
    assert np.ptp(w) > 0.02                       # the CoM lowers while walking (GaitParams)
    z = walk.dcm.column("com")[:, 2]
    assert z.min() == pytest.approx(COM0[2] + GaitParams().walk_height_change, abs=1e-9)


def test_plan_dcm_checks_its_input():
    h = HeightPlan(1.0)
    with pytest.raises(ValueError, match="switch"):
        plan_dcm([[0, 0], [1, 0]], [], [(0.0, 1.0)], [0, 0, 1], h, 0.0)
    with pytest.raises(ValueError, match="windows"):
        plan_dcm([[0, 0]], [], [(0.5, 1.0)], [0, 0, 1], h, 0.0)
    with pytest.raises(ValueError, match="too low"):
        plan_dcm([[0, 0]], [], [(0.0, 1.0)], [0, 0, 0.02], HeightPlan(0.02), 0.0)
