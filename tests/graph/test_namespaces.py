"""Two complete graphs (`escher launch --namespace`) in one DDS domain: each under its namespace,
with its own clock, and neither sees the other's robot."""
from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest
from escher_interfaces.msg import MotionState
from escher_interfaces.srv import SetBehavior
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from escher_core import topics
from tests.graph.support import LOGS, Probe, domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow]
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
SPACES = ("/r1", "/r2")
# the names every rclpy node has in the root namespace, whatever its own
ROOT_NAMES = {"/rosout", topics.PARAMETER_EVENTS}


@pytest.fixture(scope="module")
def graphs():
    LOGS.mkdir(parents=True, exist_ok=True)
    procs = []
    for ns in SPACES:
        log = open(LOGS / f"launch{ns.replace('/', '_')}.log", "w")
        procs.append((subprocess.Popen([sys.executable, "-m", "escher_bringup.cli", "launch", "--namespace", ns],
                                       env=ros_env(domain("namespaces")), stdout=log, stderr=subprocess.STDOUT,
                                       start_new_session=True), log))   # its own process group: killpg below
    probe = Probe(domain("namespaces"))
    states = {ns: [] for ns in SPACES}
    for ns in SPACES:
        probe.node.create_subscription(MotionState, topics.absolute(topics.MOTION_STATE, ns), states[ns].append, LATCHED)
    try:
        yield probe, states, procs
    finally:
        probe.close()
        for proc, log in procs:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)   # the launcher and the nodes it started
                proc.wait(5)
            log.close()


def endpoints(probe, info, topic: str) -> list[tuple[str, str]]:
    """(node name, namespace) of a topic's publishers or subscribers (info), once discovery knows them."""
    def known():
        found = info(topic)
        return found and all(e.node_name != "_NODE_NAME_UNKNOWN_" for e in found)
    assert probe.spin_until(known, 120), topic
    return sorted((e.node_name, e.node_namespace) for e in info(topic))


def test_each_graph_runs_under_its_namespace_with_its_own_clock(graphs):
    probe, states, procs = graphs
    assert probe.spin_until(lambda: all(states.values()), 240), [p.poll() for p, _ in procs]
    names = {name for name, _ in probe.node.get_topic_names_and_types()}
    stray = sorted(n for n in names - ROOT_NAMES if not n.startswith(tuple(ns + "/" for ns in SPACES)))
    assert not stray, f"topics outside the namespaces: {stray}"
    for ns in SPACES:
        for name in (topics.clock(ns), topics.absolute(topics.JOINT_STATES, ns), topics.absolute(topics.TF, ns),
                     topics.absolute(topics.ROBOT_DESCRIPTION, ns)):
            assert name in names, name
    # the one effort-command publisher of each robot is its own controller, every sensor reader its own node
    for ns in SPACES:
        node = probe.node
        assert endpoints(probe, node.get_publishers_info_by_topic, topics.absolute(topics.EFFORT_COMMANDS, ns)) \
            == [(topics.MOMENTUM_CONTROLLER, ns)]
        readers = endpoints(probe, node.get_subscriptions_info_by_topic, topics.absolute(topics.JOINT_STATES, ns))
        assert {space for _, space in readers} == {ns}
        assert endpoints(probe, node.get_publishers_info_by_topic, topics.clock(ns)) == [(topics.COMMS_MANAGER, ns)]

def test_a_behavior_asked_of_one_robot_moves_only_that_one(graphs):
    probe, states, _ = graphs
    assert probe.spin_until(lambda: all(states.values()), 240)
    for _ in range(40):   # the motion manager waits for a stable stance first
        res = probe.call(SetBehavior, topics.absolute(topics.SET_BEHAVIOR, SPACES[0]), SetBehavior.Request(behavior="stand"))
        if res.success:
            break
        probe.spin_until(lambda: False, 1.0)
    assert res.success, res.message
    assert probe.spin_until(lambda: states[SPACES[0]][-1].behavior == "stand", 60)
    probe.spin_until(lambda: False, 3.0)
    assert states[SPACES[1]][-1].behavior == "stand_prep"
