"""The fault matrix over DDS (issue 18): one box-scene graph for the module, the right palm loaded
on the box, each row of escher_bringup/fault_matrix.py a test, in the matrix's order (the box
removal last). Judged on the ground truth: pelvis drop and tilt (no fall), the palm's slide, and
an estimate either correct or aborted with its code."""
from __future__ import annotations

import json

import pytest

from escher_bringup.client import GraphClient
from escher_bringup.commands import output
from escher_bringup.commands.launch import graph_nodes
from escher_bringup.fault_matrix import COMMAND_TIMEOUT, MAX_SLIDE, MAX_TORQUE_JUMP, MU_S_TRUE, FaultMatrix
from escher_bringup.graph import Graph
from tests.graph.support import LOGS, domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow]


@pytest.fixture(scope="module")
def matrix():
    d = domain("faults")
    nodes = graph_nodes("box", mu_s=MU_S_TRUE, mu_k=0.4)
    nodes[0].params["command_timeout"] = COMMAND_TIMEOUT
    with Graph(nodes, log_dir=LOGS / "faults", env=ros_env(d)) as graph, \
            GraphClient("test_faults", domain_id=d) as client:
        m = FaultMatrix(client, graph=graph)
        m.prepare()
        yield graph, m


def check(graph, result):
    print(f"\n[faults] {json.dumps(output.strict(result.as_dict()))}")   # the row's figures (pytest -s)
    assert not graph.dead(), f"{graph.dead()} exited"
    assert result.passed, f"{result.fault}: expected {result.expected}; observed {result.observed}"
    return result


@pytest.mark.parametrize("row", ["loss_10pct_sensors_10s", "silent_left_ft_2s", "frozen_imu_2s", "silent_imu_2s"])
def test_a_sensor_fault_while_leaning_on_the_box_neither_fells_nor_slides(matrix, row):
    graph, m = matrix
    r = check(graph, m.run(row))
    assert r.figures["hand_slide_m"] <= MAX_SLIDE


def test_the_controller_killed_and_restarted_hands_over_to_joint_hold_and_back(matrix):
    graph, m = matrix
    r = check(graph, m.run("controller_killed_and_restarted"))
    assert r.figures["hold_torque_jump_nm"] <= MAX_TORQUE_JUMP
    assert r.figures["takeover_torque_jump_nm"] <= MAX_TORQUE_JUMP
    assert "right_hand" in r.figures["contacts"]


def test_an_ft_spike_during_an_estimate_is_never_a_silent_wrong_value(matrix):
    graph, m = matrix
    r = check(graph, m.run("spike_left_ft_during_estimate"))
    if r.figures["estimate_success"]:
        assert abs(r.figures["mu_s"] - MU_S_TRUE) <= 0.05 * MU_S_TRUE
    else:
        assert r.figures["estimate_code"] != 0


def test_the_box_removed_mid_estimate_aborts_it_with_its_code_and_the_robot_stays_up(matrix):
    graph, m = matrix
    r = check(graph, m.run("box_removed_during_estimate"))
    assert not r.figures["estimate_success"] and r.figures["estimate_code"] != 0
    assert r.figures["pelvis_drop_m"] <= 0.05
