"""The shipped recorded run, replayed by bag_player into a live friction_estimator over real DDS
(/clock from the bag): the service runs on the replayed sensors and refuses a second request."""
from __future__ import annotations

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


def test_a_second_request_while_one_runs_is_refused():
    from escher_interfaces.msg import FrictionEstimate
    with NodeProcess("escher_friction.friction_estimator", DOMAIN + 1) as estimator, Probe(DOMAIN + 1) as probe:
        client = probe.node.create_client(EstimateFriction, "/friction_estimator/estimate")
        assert client.wait_for_service(timeout_sec=60), estimator.output()
        states, progress = [], []
        probe.node.create_subscription(MotionState, "/motion_manager/state", states.append, LATCHED)
        probe.node.create_subscription(FrictionEstimate, "/friction_estimator/progress", progress.append, 100)
        player_params = {"bag": str(SAMPLE), "rate": 0.1, "topics": REPLAYED, "delay": 1.0}
        with NodeProcess("escher_bringup.bag_player", DOMAIN + 1, player_params):
            assert probe.spin_until(lambda: bool(states), 60)
            calls = []
            for _ in range(200):      # until the estimator has the multi_contact state and runs
                call = client.call_async(recorded_request())
                calls.append(call)
                probe.spin_until(lambda: call.done() or bool(progress), 5.0)
                if not call.done():   # accepted: it answers when the run is over
                    assert probe.spin_until(lambda: bool(progress), 120), "the run did not start"
                    break
            first = calls[-1]
            assert progress and not first.done(), "the run did not start"
            second = client.call_async(recorded_request())
            assert probe.spin_until(second.done, 60)
            assert not second.result().success and "already running" in second.result().message
            assert probe.spin_until(first.done, 300), estimator.output()[-3000:]
    assert first.result().success, first.result().message
