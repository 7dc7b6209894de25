"""The surface memory over DDS (issue 16): a fast estimate on a named surface stores it; a second
request on the same surface_id only confirms it (at most 1 s of robot time, the same result within
1 %); after `escher surfaces forget` the next request runs in full again. The recorded confirmation
re-estimates offline (`escher bag estimate --run 2`) to the live value (1e-6)."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
from escher_interfaces.srv import EstimateFriction

from escher_bringup.client import GraphClient
from escher_bringup.commands.launch import graph_nodes
from escher_bringup.graph import Graph
from escher_core import topics
from escher_core.model import names
from tests.graph.support import LOGS, domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow]
HAND = names.hand("right")
MU_S, MU_K = 0.47, 0.35          # the box's (off the 0.5 N / 15 N step grid)
SURFACE = "box_top"
ESCHER = [sys.executable, "-m", "escher_bringup.cli"]


def fast_request() -> EstimateFriction.Request:
    return EstimateFriction.Request(hand=HAND, normal_force=15.0, step=0.5, direction="y", method="fast",
                                    surface_id=SURFACE)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Three fast requests on SURFACE in one contact: full, confirmation, (forget) full; the bag."""
    folder = tmp_path_factory.mktemp("surfaces")
    memory, bag = folder / "surfaces.sqlite", folder / "run"
    d = domain("surface_memory")
    nodes = graph_nodes("box", record=str(bag), mu_s=MU_S, mu_k=MU_K)
    next(n for n in nodes if n.name == topics.FRICTION_ESTIMATOR).params["surface_memory"] = str(memory)
    next(n for n in nodes if n.name == topics.COMMS_MANAGER).params["command_timeout"] = 60.0
    responses, forgotten = [], None
    with Graph(nodes, log_dir=LOGS / "surface_memory", env=ros_env(d)) as graph, \
            GraphClient("test_surface_memory", domain_id=d) as client:
        assert client.spin_until(lambda: client.motion_state is not None, 180), graph.dead()
        client.load_hand_on_box(15.0, hand=HAND)
        for i in range(3):
            if i == 2:
                forgotten = subprocess.run([*ESCHER, "surfaces", "--path", str(memory), "--json", "forget", SURFACE],
                                           capture_output=True, text=True, timeout=120)
            responses.append(client.estimate(fast_request()))
            print(f"run {i + 1}: mu_s {responses[-1].mu_s:.4f} sigma {responses[-1].mu_s_sigma:.4f} duration "
                  f"{responses[-1].duration:.3f} s: {responses[-1].message}")
            client.wait_sim(1.0)
        behavior = client.motion_state.behavior
    return responses, forgotten, bag, behavior


def test_a_known_surface_is_confirmed_within_a_second_with_the_same_result(runs):
    (full, confirmed, _), _, _, behavior = runs
    assert full.success and confirmed.success, (full.message, confirmed.message)
    assert abs(full.mu_s - MU_S) <= 0.03 * MU_S                   # the first run is a real estimate
    assert "confirmed" in confirmed.message and "confirmed" not in full.message
    assert confirmed.duration <= 1.0 < full.duration
    assert confirmed.mu_s == pytest.approx(full.mu_s, rel=0.01)
    assert behavior == "multi_contact"                            # the hand stayed on the box throughout


def test_after_forget_the_next_request_runs_in_full(runs):
    (full, _, again), forgotten, _, _ = runs
    assert forgotten.returncode == 0, forgotten.stderr
    assert json.loads(forgotten.stdout) == {"success": True, "forgotten": SURFACE}
    assert again.success and "confirmed" not in again.message, again.message
    assert again.duration > 1.0 and again.mu_k_estimate > 0          # a full estimate: it slid
    assert "over 1 estimate(s)" in again.message                      # stored afresh, not combined
    # its accuracy is test_fast_estimation's: on a third push at the same contact it read +3.0 %
    # and +4.2 % (2026-12-25; the observer's F_T +0.17 N off the truth after the tare: issue 16)


@pytest.mark.parametrize("run", [1, 2])
def test_the_recorded_runs_re_estimate_offline_to_the_live_values(runs, run):
    responses, _, bag, _ = runs
    out = subprocess.run([*ESCHER, "bag", "estimate", str(bag), "--run", str(run), "--json"], capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    offline, live = json.loads(out.stdout), responses[run - 1]
    assert offline["run"] == run and offline["success"]
    assert offline["confirmed"] is (run == 2)
    assert offline["mu_s"] == pytest.approx(live.mu_s, abs=1e-6)
    assert offline["mu_s_sigma"] == pytest.approx(live.mu_s_sigma, abs=1e-6)
