"""The three-link reproduction of thesis Section 5.3 (three_link/scenario.py): Table 5.1, other cases
whose Algorithm 1 answer is worked out by hand, random inputs never overestimated, determinism."""
import math

import numpy as np
import pytest

from escher_core.three_link import TABLE_5_1, run_table, run_three_link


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
