"""The shipped recorded run, replayed by bag_player into a live friction_estimator over real DDS
(/clock from the bag): the live service on the replayed sensors gives the recorded mu_s."""
from __future__ import annotations


import pytest
from escher_interfaces.msg import FrictionEstimate
from escher_interfaces.srv import EstimateFriction
from std_srvs.srv import Trigger

from escher_core import topics
from escher_core.bag.reader import BagReader
from tests.graph.support import ROOT, NodeProcess, Probe, domain

pytestmark = pytest.mark.dds
DOMAIN = domain("bag_replay")
SAMPLE = ROOT / "bags" / "escher_k2_estimate.mcap"
# not the recorded estimator's own topics (a bag stores resolved names)
REPLAYED = [topics.absolute(t) for t in (*topics.SENSORS, topics.MOTION_STATE)]


def recorded_result():
    with BagReader(SAMPLE) as reader:
        return [m for _, _, m in reader.messages([topics.absolute(topics.ESTIMATE_RESULT)])][-1]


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
    response = probe.call(Trigger, topics.PLAYER_RESUME, Trigger.Request())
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
    # the sample was recorded before the estimated orientation and the force tare (issue 15): the
    # live estimator runs with the recording's settings, as the offline re-run does
    settings = {"orientation_source": "imu", "force_tare": False}
    with NodeProcess("escher_friction.friction_estimator", DOMAIN, settings) as estimator, Probe(DOMAIN) as probe:
        client = probe.node.create_client(EstimateFriction, topics.ESTIMATE)
        assert client.wait_for_service(timeout_sec=60), estimator.output()
        progress = []
        probe.node.create_subscription(FrictionEstimate, topics.ESTIMATE_PROGRESS, progress.append, 1000)
        player_params = {"bag": str(SAMPLE), "rate": rate, "topics": REPLAYED, "start_paused": True,
                         "wait_for_subscribers": True}
        with NodeProcess("escher_bringup.bag_player", DOMAIN, player_params):
            call = schedule(probe, client, recorded_request(recorded.start_time))
            resume(probe)
            assert probe.spin_until(lambda: bool(progress) or call.done(), 60), estimator.output()[-3000:]
            assert not call.done(), f"the run ended at once: {call.result().message}"
            second = client.call_async(recorded_request())
            assert probe.spin_until(second.done, 30)
            assert not second.result().success and second.result().code == FrictionEstimate.BUSY
            assert probe.spin_until(call.done, 300), estimator.output()[-3000:]
            late = client.call_async(recorded_request(recorded.start_time))
            assert probe.spin_until(late.done, 30)
    assert not late.result().success and late.result().code == FrictionEstimate.START_TIME_PAST, late.result().message
    response, last = call.result(), progress[-1]
    assert response.success, (f"{response.message}; {last.ticks} ticks used, {last.dropped_ticks} dropped "
                              f"incomplete, last at {last.elapsed:.3f} s")
    assert last.start_time == pytest.approx(recorded.start_time, abs=1e-9), "the run began on another tick"
    assert response.mu_s == pytest.approx(recorded.mu_s, rel=0.01), (
        f"live on the replay {response.mu_s:.5f}, recorded {recorded.mu_s:.5f}; "
        f"{last.ticks} ticks used, {last.dropped_ticks} dropped incomplete")
    assert last.dropped_ticks == 0, f"{last.dropped_ticks} sensor ticks were lost in the replay"
    assert response.mu_s == pytest.approx(recorded.mu_s, abs=1e-9), "same ticks, same code: same estimate"
