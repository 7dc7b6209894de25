"""AngularMomentumTask (tasks/angular_momentum.py): kdot = -K_d k about the CoM."""
import numpy as np

from escher_core.control.tasks import AngularMomentumTask

from .helpers import context, solve_rows


def test_term_asks_the_damped_centroidal_angular_momentum_rate(model, config, moving_state):
    ctx = context(model, config, *moving_state)
    term = AngularMomentumTask().term(ctx)
    qdd = solve_rows(term, ctx.layout.nx)[:model.nv]
    kdot = model.A[3:6] @ qdd + model.Adot_v[3:6]
    assert np.linalg.norm(model.hg[3:6]) > 1.0          # a real angular momentum to damp
    np.testing.assert_allclose(kdot, -config.gains.angular_momentum_kd * model.hg[3:6], atol=1e-8)
    assert term.weight == config.weights.momentum_angular
    assert set(term.cols) <= set(AngularMomentumTask().columns(ctx.layout))


def test_gain_and_weight_are_read_at_every_tick(model, config, moving_state):
    ctx = context(model, config, *moving_state)
    task = AngularMomentumTask()
    b0 = task.term(ctx).b
    config.set("gains.angular_momentum_kd", 2 * config.gains.angular_momentum_kd)
    config.set("weights.momentum_angular", 0.5)
    term = task.term(ctx)
    assert term.weight == 0.5
    kdot0 = b0 * model.mass + model.Adot_v[3:6]
    np.testing.assert_allclose(term.b * model.mass + model.Adot_v[3:6], 2 * kdot0, atol=1e-9)
