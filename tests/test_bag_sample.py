"""The shipped sample (bags/): a real recorded ESCHER estimation run reproduces its live result."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from escher_core.bag.reader import BagReader
from escher_core.friction.offline import estimate_from_bag

BAGS = Path(__file__).resolve().parents[1] / "bags"
SAMPLES = sorted(BAGS.glob("*.mcap"))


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
def test_bag_commands_read_the_sample(path, tmp_path):
    info = subprocess.run([sys.executable, "-m", "escher_bringup.cli", "bag", "info", str(path), "--json"],
                          capture_output=True, text=True, timeout=300)
    assert info.returncode == 0, info.stderr
    topics = json.loads(info.stdout)["topics"]
    assert topics["/friction_estimator/result"]["count"] == 1
    assert topics["/joint_states"]["count"] > 1000
    plot = subprocess.run([sys.executable, "-m", "escher_bringup.cli", "bag", "plot", str(path), "-o",
                           str(tmp_path / "p.png")], capture_output=True, text=True, timeout=300)
    assert plot.returncode == 0, plot.stderr
    assert (tmp_path / "p.png").stat().st_size > 10_000
