"""Issue 7: the shipped recorded run, replayed by bag_player into a live friction_estimator (real
DDS, /clock from the bag), gives the recorded mu_s within 1%."""
from __future__ import annotations

import json
from pathlib import Path

import pytest
from escher_interfaces.msg import MotionState
from escher_interfaces.srv import EstimateFriction

from escher_bringup.client import LATCHED
from escher_core.bag.reader import BagReader
from rosgraph import NodeProcess, Probe

pytestmark = pytest.mark.dds
DOMAIN = 69
SAMPLE = Path(__file__).resolve().parents[1] / "bags" / "escher_k2_estimate.mcap"
REPLAYED = ["/joint_states", "/pelvis/odom", "/left_ankle_ft/wrench", "/right_ankle_ft/wrench",
            "/pelvis_imu/imu", "/motion_manager/state"]   # not the recorded estimator's own topics


def recorded_request() -> EstimateFriction.Request:
    with BagReader(SAMPLE) as reader:
        result = [m for _, _, m in reader.messages(["/friction_estimator/result"])][-1]
    return EstimateFriction.Request(hand=result.hand, normal_force=result.f_n_desired, step=result.step,
                                    step_period=result.step_period, hold_time=result.hold_time,
                                    max_tangential_force=result.max_tangential_force, direction=result.direction)


def test_replay_into_a_live_estimator_reproduces_the_recorded_estimate():
    live = json.loads(SAMPLE.with_suffix(".json").read_text())
    request = recorded_request()
    with NodeProcess("escher_friction.friction_estimator", DOMAIN) as estimator, Probe(DOMAIN) as probe:
        client = probe.node.create_client(EstimateFriction, "/friction_estimator/estimate")
        assert client.wait_for_service(timeout_sec=60), estimator.output()
        states = []
        probe.node.create_subscription(MotionState, "/motion_manager/state", states.append, LATCHED)
        player_params = {"bag": str(SAMPLE), "rate": 0.25, "topics": REPLAYED, "delay": 1.0}
        with NodeProcess("escher_bringup.bag_player", DOMAIN, player_params) as player:
            assert probe.spin_until(lambda: bool(states), 60), player.output()
            response = None
            for _ in range(200):      # until the estimator has seen the multi_contact state too
                future = client.call_async(request)
                assert probe.spin_until(future.done, 300), estimator.output()[-3000:]
                response = future.result()
                if response.success or "not in contact" not in response.message:
                    break
            assert response.success, response.message
    assert response.mu_s == pytest.approx(live["mu_s_estimate"], rel=0.01)
