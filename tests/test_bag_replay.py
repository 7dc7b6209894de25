"""The shipped recorded run, replayed by bag_player into a live friction_estimator over real DDS
(/clock from the bag): the live service on the replayed sensors gives the recorded mu_s."""
from __future__ import annotations

from pathlib import Path

import pytest
from escher_interfaces.msg import FrictionEstimate
from escher_interfaces.srv import EstimateFriction
from std_srvs.srv import Trigger

from escher_core.bag.reader import BagReader
from rosgraph import NodeProcess, Probe

pytestmark = pytest.mark.dds
DOMAIN = 69
SAMPLE = Path(__file__).resolve().parents[1] / "bags" / "escher_k2_estimate.mcap"
REPLAYED = ["/joint_states", "/pelvis/odom", "/left_ankle_ft/wrench", "/right_ankle_ft/wrench",
            "/pelvis_imu/imu", "/motion_manager/state"]   # not the recorded estimator's own topics


def recorded_result():
    with BagReader(SAMPLE) as reader:
        return [m for _, _, m in reader.messages(["/friction_estimator/result"])][-1]


def recorded_request(start_time: float = 0.0) -> EstimateFriction.Request:
    result = recorded_result()
    return EstimateFriction.Request(hand=result.hand, normal_force=result.f_n_desired, step=result.step,
                                    step_period=result.step_period, hold_time=result.hold_time,
                                    max_tangential_force=result.max_tangential_force, direction=result.direction,
                                    start_time=start_time)


def schedule(probe, client, request):
    """Send a request for a later start tick; the estimator accepts it at once (it answers when
    the run is over), so the returned call is still pending."""
    call = client.call_async(request)
    probe.spin_until(call.done, 2.0)
    assert not call.done(), f"the scheduled request was refused: {call.result().message}"
    return call


def resume(probe) -> None:
    response = probe.call(Trigger, "/bag_player/resume", Trigger.Request())
    assert response.success, response.message


# Standalone, 1x and 2x replays deliver every tick (2x: 7 of 7 runs, also with a busy core). In one
# full-suite run on this 2-core machine both 1x and 2x lost ticks (the estimator then gave up an
# incomplete tick after 0.5 s; now tick_horizon waits 2 s for a late reliable repair); the suite
# keeps to 0.5x and 1x.
@pytest.mark.parametrize("rate", [0.5, 1.0])
def test_replay_into_the_live_estimator_gives_the_recorded_mu_s(rate):
    """Issue 7: bag_player (started paused) -> live friction_estimator, scheduled on the recorded
    start tick (request start_time), gives the recorded live mu_s within 1%; a second request
    while it runs, and afterwards one for a start tick in the past, are refused."""
    recorded = recorded_result()
    with NodeProcess("escher_friction.friction_estimator", DOMAIN) as estimator, Probe(DOMAIN) as probe:
        client = probe.node.create_client(EstimateFriction, "/friction_estimator/estimate")
        assert client.wait_for_service(timeout_sec=60), estimator.output()
        progress = []
        probe.node.create_subscription(FrictionEstimate, "/friction_estimator/progress", progress.append, 1000)
        player_params = {"bag": str(SAMPLE), "rate": rate, "topics": REPLAYED, "start_paused": True,
                         "wait_for_subscribers": True}
        with NodeProcess("escher_bringup.bag_player", DOMAIN, player_params):
            call = schedule(probe, client, recorded_request(recorded.start_time))
            resume(probe)
            assert probe.spin_until(lambda: bool(progress) or call.done(), 60), estimator.output()[-3000:]
            assert not call.done(), f"the run ended at once: {call.result().message}"
            second = client.call_async(recorded_request())
            assert probe.spin_until(second.done, 30)
            assert not second.result().success and "already running" in second.result().message
            assert probe.spin_until(call.done, 300), estimator.output()[-3000:]
            late = client.call_async(recorded_request(recorded.start_time))
            assert probe.spin_until(late.done, 30)
    assert not late.result().success and "in the past" in late.result().message, late.result().message
    response, last = call.result(), progress[-1]
    assert response.success, (f"{response.message}; {last.ticks} ticks used, {last.dropped_ticks} dropped "
                              f"incomplete, last at {last.elapsed:.3f} s")
    assert last.start_time == pytest.approx(recorded.start_time, abs=1e-9), "the run began on another tick"
    assert response.mu_s == pytest.approx(recorded.mu_s, rel=0.01), (
        f"live on the replay {response.mu_s:.5f}, recorded {recorded.mu_s:.5f}; "
        f"{last.ticks} ticks used, {last.dropped_ticks} dropped incomplete")
    assert last.dropped_ticks == 0, f"{last.dropped_ticks} sensor ticks were lost in the replay"
    assert response.mu_s == pytest.approx(recorded.mu_s, abs=1e-9), "same ticks, same code: same estimate"
