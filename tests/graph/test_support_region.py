"""Issue 14 over DDS with the real controller: the motion manager's published support region
(motion_manager/support_region) is the feet's support polygon while standing, grows with the
hand on the box, and grows again when the controller's friction.right_hand is raised through its
SetParameters service (what the friction estimator does); a CoM pushed out of the region by a
commanded CoM target (momentum_controller/com_target) is reported (MotionState code
COM_OUTSIDE_SUPPORT) within 50 ms of sim time.

How the 50 ms is measured: the crossing is the first ground-truth CoM sample (the simulator's,
500 Hz, its sim-time stamp) whose ground projection is more than com_outside_margin (0.01 m)
outside the region last published; the report's time is the stamp of the first MotionState with
COM_OUTSIDE_SUPPORT (the sim time of the joint state the motion manager found it in). Printed
beside it: the sim time (/clock, 100 Hz) at which the report reached this test.
"""
from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import PointStamped, PolygonStamped
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters

from escher_bringup.client import LATCHED, GraphClient
from escher_bringup.graph import Graph, NodeSpec
from escher_core import messages, topics
from escher_core.motion import MotionConfig
from escher_core.support.polygon import ConvexPolygon, polygon_area
from escher_interfaces.msg import MotionState
from tests.graph.support import domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow]
DOMAIN = domain("support_region")
FEET_AREA = 0.22 * 0.32      # m^2: ESCHER's soles side by side at NOMINAL_STANCE (0.20 m apart)


def vertices(msg: PolygonStamped) -> np.ndarray:
    return np.array([[p.x, p.y] for p in msg.polygon.points]).reshape(-1, 2)


@pytest.fixture(scope="module")
def graph(tmp_path_factory):
    nodes = [NodeSpec(topics.COMMS_MANAGER, {"scenario": "box", "ground_truth_rate": 500.0}),
             NodeSpec(topics.STATE_ESTIMATOR), NodeSpec(topics.MOMENTUM_CONTROLLER), NodeSpec(topics.MOTION_MANAGER)]
    with Graph(nodes, log_dir=tmp_path_factory.mktemp("logs"), env=ros_env(DOMAIN)) as g, \
            GraphClient("test_support_region", domain_id=DOMAIN) as client:
        com, regions, states = [], [], []
        client.node.create_subscription(PointStamped, topics.GROUND_TRUTH_COM, com.append, 2000)
        client.node.create_subscription(PolygonStamped, topics.SUPPORT_REGION, regions.append, LATCHED)
        client.node.create_subscription(MotionState, topics.MOTION_STATE,
                                        lambda m: states.append((client.sim_time, m)), LATCHED)
        assert client.spin_until(lambda: client.motion_state is not None and regions, 120), \
            g.log(topics.MOTION_MANAGER)
        client.request_behavior("stand")
        client.wait_sim(1.0)
        yield g, client, com, regions, states


def test_the_region_is_the_feet_polygon_then_follows_the_hand_and_its_friction(graph):
    g, client, _, regions, _ = graph
    standing = regions[-1]
    assert standing.header.frame_id == "world"
    assert polygon_area(vertices(standing)) == pytest.approx(FEET_AREA, rel=0.01)
    client.request_behavior("stand_manipulate")
    client.wait_sim(1.0)
    client.hand_to_box()
    client.wait_sim(1.0)
    assert client.set_contact("right_hand", True, 15.0).success
    client.wait_sim(2.0)
    loaded = polygon_area(vertices(regions[-1]))
    assert FEET_AREA * 1.02 < loaded < FEET_AREA * 1.2            # a 15 N hand at mu 0.2 adds a little
    n, t_set = len(regions), client.sim_time
    req = SetParameters.Request(parameters=[Parameter(name="friction.right_hand", value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE, double_value=0.5))])
    res = client.call(SetParameters, topics.set_parameters(topics.MOMENTUM_CONTROLLER), req)
    assert res.results[0].successful, res.results[0].reason
    assert client.spin_until(lambda: len(regions) > n, 30), g.log(topics.MOTION_MANAGER)
    widened = regions[-1]
    assert messages.stamp_seconds(widened) >= t_set - 0.01
    assert polygon_area(vertices(widened)) > loaded * 1.02        # the wider cone widens the region
    assert ConvexPolygon(vertices(widened)).signed_distance(vertices(regions[n - 1]).mean(axis=0)) > 0.05
    assert client.motion_state.behavior == "multi_contact" and not g.dead()


def test_a_com_pushed_out_of_the_region_is_reported_within_50_ms(graph):
    g, client, com, regions, states = graph
    region = ConvexPolygon(vertices(regions[-1]))
    margin = MotionConfig.load().com_outside_margin
    now = com[-1].point
    assert region.signed_distance((now.x, now.y)) > 0.05
    target = PointStamped()
    target.header.frame_id = "world"
    target.point.x, target.point.y, target.point.z = float(region.vertices[:, 0].max()) + 0.05, now.y, now.z
    pub = client.node.create_publisher(PointStamped, topics.COM_TARGET, 10)
    client.spin_until(lambda: pub.get_subscription_count() > 0, 10)
    t_push, n = client.sim_time, len(states)
    pub.publish(target)

    def reported():
        return next(((t, m) for t, m in states[n:] if m.code == MotionState.COM_OUTSIDE_SUPPORT), None)

    assert client.spin_until(lambda: reported() is not None, 300), g.log(topics.MOTION_MANAGER)
    client.wait_sim(0.1)
    received, report = reported()
    outside = [messages.stamp_seconds(m) for m in com if messages.stamp_seconds(m) > t_push
               and region.signed_distance((m.point.x, m.point.y)) < -margin]
    assert outside, "the CoM never left the region"
    crossed, t_report = outside[0], messages.stamp_seconds(report)
    print(f"CoM {margin} m outside the region at sim {crossed:.3f} s (ground truth); reported at stamp "
          f"{t_report:.3f} s ({1e3 * (t_report - crossed):+.0f} ms), received at sim ~{received:.2f} s "
          f"({1e3 * (received - crossed):+.0f} ms, /clock at 100 Hz)")
    assert t_report - crossed <= 0.05
    assert t_report - crossed >= -0.05     # not before the CoM left: no false report
    assert all(m.code != MotionState.COM_OUTSIDE_SUPPORT for _, m in states[:n])
