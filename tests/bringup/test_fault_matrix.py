"""The fault matrix's own pieces that need no graph: the effort-jump measure of the process row
and the Graph's kill / restart refusals."""
from __future__ import annotations

import math

import numpy as np
import pytest

from escher_bringup.fault_matrix import ROW_ORDER, EffortWatch
from escher_bringup.graph import Graph, NodeSpec


def test_largest_jump_is_the_biggest_one_tick_change_of_one_joint_in_the_window():
    e = EffortWatch()
    e.efforts = [(0.001 * k, np.array([1.0, 2.0 + (25.0 if k >= 5 else 0.0)])) for k in range(10)]
    assert e.largest_jump(0.0, 0.009) == pytest.approx(25.0)
    assert e.largest_jump(0.0, 0.0035) == pytest.approx(0.0)
    assert math.isnan(e.largest_jump(1.0, 2.0))       # no tick in the window


def test_kill_and_restart_name_a_node_of_the_graph():
    g = Graph([NodeSpec("comms_manager")])
    with pytest.raises(ValueError, match="not in this graph"):
        g.kill("momentum_controller")
    with pytest.raises(ValueError, match="not in this graph"):
        g.restart("momentum_controller")


def test_the_process_row_runs_before_the_box_removal():
    assert ROW_ORDER.index("controller_killed_and_restarted") < ROW_ORDER.index("box_removed_during_estimate")
