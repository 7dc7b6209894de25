"""The node packages never read the simulator's truth: not one of their .py files mentions
ground_truth (their subscriptions over DDS: tests/graph/test_state_estimation.py)."""
from __future__ import annotations

from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "escher_ws" / "src"
NODE_PACKAGES = ("escher_control", "escher_friction", "escher_motion", "escher_state")


@pytest.mark.parametrize("package", NODE_PACKAGES)
def test_a_node_package_never_mentions_ground_truth(package):
    files = sorted((SRC / package).rglob("*.py"))
    assert files, f"{package} has no Python files"
    mentions = [f"{p.relative_to(SRC)}:{i}" for p in files
                for i, line in enumerate(p.read_text().splitlines(), 1) if "ground_truth" in line]
    assert not mentions, mentions
