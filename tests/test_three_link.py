"""The three-link reproduction of thesis Section 5.3 (escher_core.three_link, `escher three-link`):
Table 5.1, other cases whose Algorithm 1 answer is worked out by hand, the base-sensor force
inference against ground truth, determinism and the command's handling of bad input."""
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from escher_core.three_link import TABLE_5_1, run_table, run_three_link
from escher_core.three_link.arm_model import ThreeLinkModel
from escher_core.three_link.world import ThreeLinkWorld

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ESCHER = [sys.executable, "-m", "escher_bringup.cli", "three-link"]


def expected(mu_s, mu_k, f_n, k):
    """Algorithm 1 on an exact Coulomb contact, by hand: the last multiple of k at or below
    mu_s F_N sticks and is the maximum, unless the kinetic force mu_k F_N read after the slip is
    above it (then the kinetic reading is the maximum). Returns (F_T,max, periods until the drop)."""
    n = math.floor(mu_s * f_n / k + 1e-9)
    if mu_k * f_n > n * k:
        return mu_k * f_n, n + 2
    return n * k, n + 1


@pytest.fixture(scope="module")
def table():
    return run_table()


def test_table_5_1_reproduced(table):
    # the thesis values of issue 3: I 0.360 0.360 0.330, II 0.360 0.360 0.358, III 0.300 0.280 0.250
    assert [r["thesis_mu_s"] for r in TABLE_5_1] == [0.360, 0.360, 0.330, 0.360, 0.360, 0.358,
                                                     0.300, 0.280, 0.250]
    assert [r["step"] for r in TABLE_5_1] == [0.10, 0.20, 0.55] * 3
    assert len(table) == 9
    for row, run in table:
        r = run.result
        s = run.summary()
        # the acceptance: each row equals the thesis's measured mu_s within 0.001
        assert abs(r.mu_s - row["thesis_mu_s"]) <= 0.001 + 1e-9, (row, s)
        assert r.slip_detected and r.reason == "slip"
        assert r.mu_s <= row["mu_s"] * 1.005
        # and equals the hand-worked Algorithm 1 answer (F_T,max to 0.1%, the period count exactly)
        f_max, periods = expected(row["mu_s"], row["mu_k"], row["normal_force"], row["step"])
        assert r.f_t_max == pytest.approx(f_max, rel=1e-3)
        assert len(r.measurements) == periods
        assert r.duration == pytest.approx(periods * 1.0, abs=1e-6)
        # the force Algorithm 1 saw (base sensor + dynamics) is the true contact force
        assert s["max_inference_error"] < 1e-6
        assert r.f_n_at_max == pytest.approx(row["normal_force"], rel=2e-3)


def test_table_stick_limit_is_exact(table):
    # III, k = 0.1: 1.5 N sticks although mu_s F_N = 1.501 N is only 0.067% above it, 1.6 N slips
    row, run = table[6]
    assert row["simulation"] == "III" and row["step"] == 0.1
    m = run.result.measurements
    assert m[-2].f_t_desired == pytest.approx(1.5) and m[-2].f_t == pytest.approx(1.5, abs=1e-6)
    assert m[-1].f_t_desired == pytest.approx(1.6)
    assert m[-1].f_t == pytest.approx(0.25001 * m[-1].f_n, rel=2e-3)     # kinetic after slip
    tr = run.trace
    sticking = tr["t"] < m[-2].t + 1e-9
    assert not tr["sliding"][(tr["t"] > 1.5) & sticking].any()


@pytest.mark.parametrize("mu_s, mu_k, f_n, k, kwargs, f_max, duration", [
    # 7 x 0.7 = 4.9 N sticks under 5 N, 5.6 N slips -> reads 3 N: mu_s = 0.49 after 8 periods
    (0.5, 0.3, 10.0, 0.7, {}, 4.9, 8.0),
    # 2.7 N sticks under 3.2 N, 3.6 N slips -> kinetic 2.8 N is above 2.7 N: the maximum is kinetic
    (0.8, 0.7, 4.0, 0.9, {}, 2.8, 5.0),
    # 0.5 s periods: 6 x 0.5 = 3.0 N sticks under 3.2 N, 3.5 N slips: 7 periods = 3.5 s
    (0.4, 0.2, 8.0, 0.5, {"period": 0.5}, 3.0, 3.5),
    # hold 2.5 s: max 1.8 N (under 2.0 N) at t = 6 s, slip at 7 s, the run ends at 6 + 2.5 s
    (0.4, 0.2, 5.0, 0.3, {"hold_time": 2.5}, 1.8, 8.5),
    # coarse to fine, Table 5.1 I at k = 0.55 (-8.7 %): 1.65 N sticks, 2.2 N slips (t = 4 s); F_T,d = 0
    # for [4, 5) s; from the measured 1.65 N by 0.1: 1.75 N sticks, 1.85 N slips at 7 s (-3.1 %)
    (0.36125, 0.19125, 5.0, 0.55, {"fine_step": 0.1}, 1.75, 7.0),
    # Table 5.1 III at k = 0.55 (-16.7 %): the coarse maximum is the kinetic 1.25005 N; the fine pass
    # from it holds 1.35005 and 1.45005 N under the 1.501 N limit, 1.55005 N slips at 8 s (-3.4 %)
    (0.30020, 0.25001, 5.0, 0.55, {"fine_step": 0.1}, 1.45005, 8.0),
])
def test_other_cases_worked_by_hand(mu_s, mu_k, f_n, k, kwargs, f_max, duration):
    run = run_three_link(mu_s, mu_k, f_n, k, **kwargs)
    r = run.result
    assert r.slip_detected and r.reason == "slip"
    assert r.f_t_max == pytest.approx(f_max, rel=2e-3)
    assert r.mu_s == pytest.approx(f_max / f_n, rel=2e-3)
    assert r.duration == pytest.approx(duration, abs=1e-6)
    assert r.mu_s <= mu_s * 1.005


def test_never_overestimates_random_inputs():
    rng = np.random.default_rng(7)
    done = 0
    while done < 3:
        mu_s = float(rng.uniform(0.2, 0.9))
        mu_k = float(rng.uniform(0.3, 0.95) * mu_s)
        f_n = float(rng.uniform(2.0, 25.0))
        ratio = float(rng.uniform(2.2, 5.5))       # mu_s F_N / k: a short run
        if min(ratio % 1.0, 1.0 - ratio % 1.0) < 0.02:
            continue                               # not within 2% of a multiple: no knife edge
        k = mu_s * f_n / ratio
        r = run_three_link(mu_s, mu_k, f_n, k).result
        f_max, _ = expected(mu_s, mu_k, f_n, k)
        assert r.mu_s <= mu_s * 1.005, (mu_s, mu_k, f_n, k, r.mu_s)
        assert r.mu_s == pytest.approx(f_max / f_n, rel=5e-3), (mu_s, mu_k, f_n, k)
        done += 1


def test_deterministic():
    a = run_three_link(0.30020, 0.25001, 5.0, 0.55)
    b = run_three_link(0.30020, 0.25001, 5.0, 0.55)
    assert a.result == b.result
    for key in a.trace:
        assert np.array_equal(a.trace[key], b.trace[key]), key


def test_base_sensor_at_rest_carries_the_arm_and_the_push():
    # arm held still against the wall with no normal force: the mount carries the weight only
    model = ThreeLinkModel()
    assert model.total_mass == pytest.approx(3 * 17.4 + 0.5 + 2.0 + 0.001)
    with ThreeLinkWorld(0.5, 0.3) as world:
        q, v = world.joint_state()
        world.step(model.nonlinear_effects(q, v))
        assert world.base_force() == pytest.approx([0.0, 0.0, model.total_mass * 9.81], abs=1e-6)
        assert not world.ground_truth()["in_contact"] or abs(world.ground_truth()["f_n"]) < 1e-6
        tip = world.ground_truth()["tip"]
        assert tip == pytest.approx([world.wall_x - 0.02, 0.0, 0.45], abs=1e-6)


def _cli(*args, timeout=120):
    return subprocess.run(ESCHER + list(args), capture_output=True, text=True, timeout=timeout,
                          cwd=ROOT)


def test_cli_json_and_plot(tmp_path):
    png = tmp_path / "fig.png"
    out = _cli("--mu-s", "0.36125", "--mu-k", "0.19125", "--normal-force", "5", "--step", "0.55",
               "--json", "--plot", str(png))
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    for key in ("mu_s_estimate", "mu_s_true", "error_percent", "f_t_max", "f_n_at_max",
                "duration_s", "slip_detected"):
        assert key in d
    assert d["mu_s_estimate"] == pytest.approx(0.330, abs=1e-4)   # 1.65 N / 5 N (Table 5.1: 0.330)
    assert d["error_percent"] == pytest.approx((0.33 - 0.36125) / 0.36125 * 100, abs=0.05)
    assert d["slip_detected"] is True and d["duration_s"] == pytest.approx(4.0)
    assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("args, word", [
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "0", "--step", "0.1"], "--normal-force"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "-5", "--step", "0.1"], "--normal-force"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "0"], "--step"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "-0.1"], "--step"),
    (["--mu-s", "0.3", "--mu-k", "0.5", "--normal-force", "5", "--step", "0.1"], "--mu-k"),
    (["--mu-s", "nan", "--mu-k", "0.2", "--normal-force", "5", "--step", "0.1"], "--mu-s"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "nan", "--step", "0.1"], "--normal-force"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "inf"], "--step"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--step", "0.1"], "--normal-force"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step"], "--step"),
    (["--mu-k", "0.2", "--normal-force", "5", "--step", "0.1"], "--mu-s"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "0.1", "--period", "0"],
     "--period"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "0.1", "--plot",
      "/nonexistent/folder/x.png"], "--plot"),
    (["--table", "--step", "0.1"], "--step"),
])
def test_cli_rejects_bad_input(args, word):
    out = _cli(*args, timeout=60)
    assert out.returncode != 0
    assert word in out.stderr
    assert "Traceback" not in out.stderr and out.stdout == ""


def _hold(mu_s, mu_k, f_n, f_t, seconds=1.0):
    """Press the wall with (f_n, f_t) through the force controller; return whether it slipped."""
    from escher_core.three_link.controller import EndEffectorForceController
    from escher_core.three_link.world import WALL_NORMAL, WALL_TANGENT
    model = ThreeLinkModel()
    with ThreeLinkWorld(mu_s, mu_k) as world:
        ctrl = EndEffectorForceController(model, world.q_initial, -WALL_NORMAL, WALL_TANGENT)
        n = int(round(seconds / world.dt))
        for i in range(2 * n):
            q, v = world.joint_state()
            world.step(ctrl.torques(q, v, f_n, f_t if i >= n else 0.0))
        truth = world.ground_truth()
        return world.contact.slip_events > 0, truth


@pytest.mark.parametrize("fraction, slips", [(0.999, False), (0.9999, False), (1.001, True)])
def test_arm_stick_limit_within_0_1_percent(fraction, slips):
    # mu_s F_N = 0.3 * 10 N = 3 N: 0.1% and 0.01% below it hold for 1 s, 0.1% above it slips
    # (3 mN over the limit: the tangential damping of 100 N*s/m lets it creep at 3e-5 m/s, above
    # the 1e-5 m/s at which a contact on the Coulomb limit counts as sliding)
    slipped, truth = _hold(0.3, 0.2, 10.0, fraction * 3.0)
    assert slipped == slips
    if not slips:
        assert truth["f_t"] == pytest.approx(fraction * 3.0, rel=1e-6)
        assert truth["f_n"] == pytest.approx(10.0, rel=1e-6)
    else:
        assert truth["sliding"] and truth["f_t"] == pytest.approx(0.2 * truth["f_n"], rel=1e-3)


def test_inferred_force_is_zero_off_the_wall_while_the_arm_swings():
    # torques that pull the tip away from the wall and swing the arm: no contact, so the force
    # inferred from the base sensor (eq. 5.3 analogue) must be zero although the base force
    # changes by hundreds of N with the arm's momentum
    from escher_core.three_link.world import WALL_NORMAL
    model = ThreeLinkModel()
    with ThreeLinkWorld(0.5, 0.3) as world:
        q, v = world.joint_state()
        worst, base_swing, fastest = 0.0, 0.0, 0.0
        for i in range(400):
            tip = model.tip_position(q)
            j = model.point_jacobian(q, tip)
            tau = model.nonlinear_effects(q, v) + j.T @ (60.0 * WALL_NORMAL) \
                + np.array([-40.0, 25.0, -10.0]) * math.sin(i * 0.02)
            world.step(tau)
            q1, v1 = world.joint_state()
            f_base = world.base_force()
            f_e = model.end_effector_force(f_base, q, v, (v1 - v) / world.dt)
            assert not world.ground_truth()["in_contact"] or i < 2
            if i >= 2:
                worst = max(worst, float(np.linalg.norm(f_e)))
            base_swing = max(base_swing, float(np.linalg.norm(
                f_base - [0.0, 0.0, model.total_mass * 9.81])))
            fastest = max(fastest, float(np.abs(v1).max()))
            q, v = q1, v1
    assert fastest > 0.5 and base_swing > 50.0
    assert worst < 1e-6
