"""The comms manager's lockstep pipeline over real DDS (issue 12): the step from tick k to k+1 waits
for the command answering tick k-1, so the sensors of the tick after the last answered one are out
while the loop waits; a silent controller whose command publisher is still matched is waited for
(no drop after command_timeout); once its publisher has gone it is dropped after command_timeout
and the robot goes back to joint hold, the sim time running again."""
from __future__ import annotations

import time

import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from escher_core import topics
from tests.graph.support import NodeProcess, Probe, domain

pytestmark = pytest.mark.dds
DOMAIN = domain("lockstep_pipeline")
TIMEOUT = 0.5          # s of wall time, the comms manager's command_timeout here
TICK = 1e-3            # s, one physics and control tick (1 kHz)
STOP = 2.0             # s of sim time after the first state it answers: the stand-in answers the states
                       # stamped before that, then falls silent (the sim free-runs in joint hold until the
                       # first answer, so how far it got by then depends on the machine's load)


def stamp_of(msg) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def test_a_silent_controller_is_waited_for_and_dropped_once_its_publisher_has_gone():
    with NodeProcess("escher_comms.comms_manager", DOMAIN, {"scenario": "standing", "command_timeout": TIMEOUT}) as comms:
        with Probe(DOMAIN) as probe:
            joints: list[JointState] = []
            answered: list[float] = []
            stop: list[float] = []
            pub = probe.node.create_publisher(JointState, topics.EFFORT_COMMANDS, 10)

            def on_joints(msg: JointState) -> None:
                joints.append(msg)
                if not stop:
                    stop.append(stamp_of(msg) + STOP)
                if stamp_of(msg) < stop[0] - TICK / 2:   # a controller stand-in: zero efforts, the state's stamp
                    cmd = JointState(name=list(msg.name), effort=[0.0] * len(msg.name))
                    cmd.header.stamp = msg.header.stamp
                    pub.publish(cmd)
                    answered.append(stamp_of(msg))

            probe.node.create_subscription(JointState, topics.JOINT_STATES, on_joints,
                                           QoSProfile(depth=2000, reliability=ReliabilityPolicy.RELIABLE))
            assert probe.spin_until(lambda: answered and answered[-1] > stop[0] - 1.5 * TICK, 120), comms.output()
            assert "controller connected" in comms.output()
            last = answered[-1]
            # silent for 3 command_timeouts, publisher still matched: waited for, not dropped
            end = time.monotonic() + 3 * TIMEOUT
            probe.spin_until(lambda: time.monotonic() > end, 10 * TIMEOUT)
            newest = max(stamp_of(m) for m in joints)
            assert abs(newest - (last + 2 * TICK)) < 1e-6, (last, newest)   # tick j+2 out, waiting for j+1
            assert comms.alive() and "waiting" in comms.output()
            assert "dropped" not in comms.output()
            # the publisher gone: dropped after command_timeout, joint hold, the sim time runs again
            probe.node.destroy_publisher(pub)
            assert probe.spin_until(lambda: stamp_of(joints[-1]) > newest + 0.2, 60), comms.output()
            assert "its command publisher is gone" in comms.output()
