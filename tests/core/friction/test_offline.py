"""Offline re-estimation (escher_core.friction.offline) of the shipped sample (bags/): a real
recorded ESCHER estimation run reproduces its live result, to the last bit."""
from __future__ import annotations

import json
import math

import pytest

from escher_core import paths
from escher_core.bag.reader import BagReader
from escher_core.friction.offline import OfflineError, estimate_from_bag

SAMPLES = sorted((paths.repo_root() / "bags").glob("*.mcap"))


def test_a_sample_is_shipped_and_small():
    assert SAMPLES, "bags/ holds no recorded run"
    for path in SAMPLES:
        assert path.stat().st_size <= 10 * 1024 * 1024


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.name)
def test_sample_reproduces_its_recorded_live_result(path):
    live = json.loads(path.with_suffix(".json").read_text())
    with BagReader(path) as reader:
        offline = estimate_from_bag(lambda topics: reader.messages(list(topics)))
    assert offline["mu_s"] == pytest.approx(live["mu_s_estimate"], abs=1e-6)
    assert offline["live_mu_s"] == pytest.approx(live["mu_s_estimate"], abs=1e-12)


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.name)
def test_the_recorded_run_is_read_in_todays_names(path):
    """The sample was recorded when the wire named a hand by its side ("right"): the bag reader
    gives the contact name, so the request re-runs as the live one did."""
    with BagReader(path) as reader:
        offline = estimate_from_bag(reader.messages_present)
    assert offline["hand"] == "right_hand" and offline["success"]


def _progress(start_time: float, phase: str, **fields):
    """A FrictionEstimate-like progress message of a fast run (the fields recorded_run reads)."""
    from types import SimpleNamespace
    base = dict(start_time=start_time, phase=phase, hand="right_hand", f_n_desired=15.0, step=0.5, step_period=1.0,
                hold_time=3.5, max_tangential_force=30.0, direction="y", fine_step=0.0, method="fast",
                ramp_rate=10.0, conservative_sigmas=0.0, surface_id="box_top", calibration_time=0.5,
                fast_force_cutoff_hz=0.0, imu_weight_setting=-1.0, orientation_source=0, force_tare=True,
                imu_crossover_hz=0.0, stored_mu_s=math.nan, stored_mu_s_sigma=math.nan, stored_mu_k=math.nan,
                stored_mu_k_sigma=math.nan, confirm_sigmas=2.0, confirm_margin=0.03, confirm_ramp_rate=40.0,
                confirm_calibration_time=0.2, confirm_hold_time=0.3)
    return SimpleNamespace(**{**base, **fields})


def test_the_second_recorded_run_a_confirmation_is_read_with_its_stored_surface():
    """A bag of a full fast run, then a confirmation of the surface it stored: --run 2 reads the
    stored value and the confirmation settings the live run used (not the defaults)."""
    from escher_core.friction.offline import PROGRESS, recorded_run
    stored = dict(stored_mu_s=0.471, stored_mu_s_sigma=0.003, stored_mu_k=0.35, stored_mu_k_sigma=0.002,
                  confirm_sigmas=1.5, confirm_margin=0.05, confirm_hold_time=0.4)
    messages = [(PROGRESS, 0, _progress(10.0, "calibrating")), (PROGRESS, 1, _progress(10.0, "estimating")),
                (PROGRESS, 2, _progress(20.0, "calibrating", **stored)),
                (PROGRESS, 3, _progress(20.0, "confirming", **stored))]
    first = recorded_run(messages)
    assert first.start_time == 10.0 and first.stored is None
    second = recorded_run(messages, run=2)
    assert second.start_time == 20.0 and second.request.surface_id == "box_top"
    assert (second.stored.mu_s, second.stored.mu_s_sigma, second.stored.mu_k) == (0.471, 0.003, 0.35)
    assert (second.request.confirm_sigmas, second.request.confirm_margin, second.request.confirm_hold_time) == (1.5, 0.05, 0.4)
    with pytest.raises(OfflineError, match="holds 2 estimation run"):
        recorded_run(messages, run=3)
    with pytest.raises(OfflineError, match="not accepted"):
        recorded_run(messages, run=0)


def test_a_confirmation_recorded_before_the_stored_fields_is_refused_with_the_reason():
    from escher_core.friction.offline import PROGRESS, recorded_run
    old = _progress(20.0, "confirming", stored_mu_s=0.0)      # a field's zero: a bag from before it
    with pytest.raises(OfflineError, match="before the bag kept the stored value"):
        recorded_run([(PROGRESS, 0, old)])
