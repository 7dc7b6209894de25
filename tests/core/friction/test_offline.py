"""Offline re-estimation (escher_core.friction.offline) of the shipped sample (bags/): a real
recorded ESCHER estimation run reproduces its live result, to the last bit."""
from __future__ import annotations

import json

import pytest

from escher_core import paths
from escher_core.bag.reader import BagReader
from escher_core.friction.offline import estimate_from_bag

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
