"""Graph names (escher_core.topics): written once and relative; a node's own are private (~/),
a bag's are resolved. Checked over the tree: no module writes a graph name as a string literal."""
from __future__ import annotations

import ast

import pytest

from escher_core import paths, topics
from escher_core.model import names

ROOT = paths.repo_root()
SOURCES = [*(ROOT / "escher_ws" / "src").rglob("*.py"), *(ROOT / "tools").glob("*.py"), *(ROOT / "tests").rglob("*.py")]


def graph_names() -> set[str]:
    """Every topic and service name of escher_core.topics, relative and resolved."""
    nodes = {topics.COMMS_MANAGER, topics.MOMENTUM_CONTROLLER, topics.MOTION_MANAGER, topics.FRICTION_ESTIMATOR,
             topics.STATE_ESTIMATOR, topics.BAG_RECORDER, topics.BAG_PLAYER, topics.GROUND_TRUTH}
    found = {v for k, v in vars(topics).items() if k.isupper() and isinstance(v, str) and v not in nodes}
    found |= set(topics.ANKLE_FT.values()) | {topics.get_parameters(n) for n in (topics.MOMENTUM_CONTROLLER,)}
    found |= {topics.ground_truth_hand(h, q) for h in names.HANDS for q in ("wrench", "slip_velocity", "sliding")}
    return found | {topics.absolute(n) for n in found}


def test_a_nodes_own_names_are_private_and_a_bag_stores_resolved_ones():
    assert topics.private(topics.MOTION_MANAGER, topics.MOTION_STATE) == "~/state"
    with pytest.raises(ValueError, match="not a name of node"):
        topics.private(topics.COMMS_MANAGER, topics.MOTION_STATE)
    assert topics.absolute(topics.JOINT_STATES) == "/" + topics.JOINT_STATES
    assert topics.absolute(topics.JOINT_STATES, "/r1") == "/r1/" + topics.JOINT_STATES
    assert topics.absolute(topics.CLOCK, "/r1") == topics.CLOCK == topics.absolute(topics.CLOCK)   # stays absolute
    assert not [n for n in topics.RECORDED + topics.SENSORS if n.startswith("/")]


def test_no_module_writes_a_graph_name_as_a_literal():
    known, written = graph_names(), []
    for path in SOURCES:
        if path.name == "topics.py" and path.parent.name == "escher_core":
            continue
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in known:
                written.append(f"{path.relative_to(ROOT)}:{node.lineno}: {node.value!r}")
    assert not written, "graph names belong in escher_core.topics:\n" + "\n".join(written)
