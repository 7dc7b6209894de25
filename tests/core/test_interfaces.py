"""The machine-readable codes: the core's enums and the constants of escher_interfaces are the same
values (a client decides on the code, never on the message's words), and every answer carries one."""
from __future__ import annotations

import re

import pytest

from escher_core import paths
from escher_core.friction.lifecycle import RunCode
from escher_core.friction.observer import ORIENTATIONS
from escher_core.locomotion.runner import WalkState
from escher_core.motion.codes import MotionCode
from escher_core.sim.disturbances import PushCode

INTERFACES = paths.repo_root() / "escher_ws" / "src" / "escher_interfaces"
STATE_CONSTANTS = {"RUNNING", "SUCCEEDED", "ABORTED"}     # FrictionEstimate.state, not a code
ORIENTATION_CONSTANTS = {f"ORIENTATION_{name.upper()}": code for name, code in ORIENTATIONS.items()}


def constants(path) -> dict[str, int]:
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^uint8 ([A-Z_]+)=(\d+)", path.read_text(), re.M)}


@pytest.mark.parametrize("msg,enum,skip", [("MotionState", MotionCode, set()),
                                             ("FrictionEstimate", RunCode, STATE_CONSTANTS | set(ORIENTATION_CONSTANTS)),
                                             ("WalkStatus", WalkState, set())])
def test_the_message_constants_are_the_core_codes(msg, enum, skip):
    found = {k: v for k, v in constants(INTERFACES / "msg" / f"{msg}.msg").items() if k not in skip}
    assert found == {c.name: c.value for c in enum}


def test_the_orientation_sources_of_the_message_are_the_observers():
    found = constants(INTERFACES / "msg" / "FrictionEstimate.msg")
    assert {k: v for k, v in found.items() if k.startswith("ORIENTATION_")} == ORIENTATION_CONSTANTS
    assert ORIENTATIONS["imu"] == 0      # the zero of a bag recorded before the field: the IMU's own


def test_the_service_constants_are_the_core_codes():
    assert constants(INTERFACES / "srv" / "ApplyWrench.srv") == {c.name: c.value for c in PushCode}


@pytest.mark.parametrize("srv", ["SetBehavior", "SetContact", "EstimateFriction", "ApplyWrench", "WalkTo", "Footsteps"])
def test_every_answer_carries_a_code(srv):
    response = (INTERFACES / "srv" / f"{srv}.srv").read_text().split("---", 1)[1]
    assert re.search(r"^uint8 code\b", response, re.M)


def test_the_generated_classes_carry_the_same_values():
    from escher_interfaces.msg import FrictionEstimate, MotionState, WalkStatus
    from escher_interfaces.srv import ApplyWrench
    assert all(getattr(ApplyWrench.Response, c.name) == c.value for c in PushCode)
    assert all(getattr(MotionState, c.name) == c.value for c in MotionCode)
    assert all(getattr(WalkStatus, c.name) == c.value for c in WalkState)
    assert all(getattr(FrictionEstimate, c.name) == c.value for c in RunCode)
