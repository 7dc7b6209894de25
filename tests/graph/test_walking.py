"""Walking over DDS (issue 13 acceptance): the lockstep graph, the comms manager, the momentum
controller and the motion manager as separate processes; walk_to / footsteps called like a user;
measured on the simulator's ground truth (ground_truth/pelvis/odom, read by the test only).

One graph for the module: the walks follow one another from where the last one stood."""
from __future__ import annotations

import math

import pytest
from escher_interfaces.msg import MotionState

from escher_bringup.client import LATCHED, GraphClient
from escher_bringup.commands.launch import start_pose
from escher_bringup.graph import Graph, NodeSpec
from escher_bringup.walk_session import WalkSession
from escher_core import topics
from escher_core.locomotion.acceptance import ARM_TOLERANCE_DEG, GOALS, MANIPULATE_ARM, PUSH_NEWTONS, SIX_STEPS
from escher_core.locomotion.report import POSITION_TOLERANCE, YAW_TOLERANCE
from escher_core.locomotion.walker import GAIT_PHASES
from escher_core.model.postures import NOMINAL_STANCE
from tests.graph.support import domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow]
DOMAIN = domain("walking")
FIGURES = ("steps", "distance_m", "duration_s", "mean_speed_mps", "final_position_error_m", "final_yaw_error_deg",
           "arm_max_error_deg", "fell", "base_velocity_rms_error_mps", "base_final_position_error_m")
BASE_VELOCITY_RMS = 0.05        # m/s, issue 15: the base estimate while walking 2 m
BASE_DRIFT = 0.02               # of the distance walked, issue 15


@pytest.fixture(scope="module")
def walking(tmp_path_factory):
    # a 10 s command timeout: on a loaded machine a node may stall over the default 1 s
    nodes = [NodeSpec(topics.COMMS_MANAGER, {"scenario": "standing", "command_timeout": 10.0}),
             NodeSpec(topics.STATE_ESTIMATOR, start_pose("standing")),     # pelvis/odom (issue 15)
             NodeSpec(topics.MOMENTUM_CONTROLLER),
             NodeSpec(topics.MOTION_MANAGER)]
    with Graph(nodes, log_dir=tmp_path_factory.mktemp("logs"), env=ros_env(DOMAIN)) as g, \
            GraphClient("test_walking", domain_id=DOMAIN) as client:
        states: list[MotionState] = []
        client.node.create_subscription(MotionState, topics.MOTION_STATE, states.append, LATCHED)
        session = WalkSession(client, g)
        session.stand()
        yield session, states
        session.close()


def _within_bounds(r: dict) -> None:
    print("walk report:", {k: r.get(k) for k in FIGURES})        # the figures, with pytest -s
    assert r["success"] and not r["fell"] and r["finished"], r
    assert r["final_position_error_m"] <= POSITION_TOLERANCE, r
    assert r["final_yaw_error_deg"] <= YAW_TOLERANCE, r


def _behavior(session, behavior: str) -> None:
    """Into `behavior` through stand (and stand_manipulate for a _manipulate one): Table 3.1's transitions."""
    c = session.client
    if c.motion_state.behavior == behavior:
        return
    base = "stand_manipulate" if behavior.endswith("manipulate") else "stand"
    for b in dict.fromkeys(("stand", base, behavior)):
        if c.motion_state.behavior != b:
            c.request_behavior(b)
            c.wait_sim(0.3 if b == behavior else 0.8)


def test_walks_2_m_forward_at_a_quarter_metre_per_second(walking):
    session, states = walking
    states.clear()
    r = session.walk_to(GOALS["forward"].x, 0.0, 0.0)
    _within_bounds(r)
    assert r["distance_m"] == pytest.approx(2.0, abs=POSITION_TOLERANCE)
    assert r["mean_speed_mps"] >= 0.25, r
    mine = [s for s in states if s.plan_id == r["plan_id"]]
    assert {s.gait_phase for s in mine} == set(GAIT_PHASES)       # the locomotion machine's phases
    done = [s.steps_done for s in mine]
    assert done == sorted(done) and done[-1] == r["steps"] == mine[-1].steps_planned
    assert mine[-1].code == MotionState.WALK_DONE and mine[-1].behavior == "walk"
    # the controller walked on the state estimator's base (realistic sensors): its error against the truth
    assert r["base_samples"] >= 0.9 * r["duration_s"] * 100, r    # the truth comes at ground_truth_rate 100 Hz
    assert r["base_velocity_rms_error_mps"] <= BASE_VELOCITY_RMS, r
    assert r["base_final_position_error_m"] <= BASE_DRIFT * r["distance_m"], r


@pytest.mark.parametrize("goal", ["turn", "sidestep"])
def test_turns_90_deg_in_place_and_sidesteps_half_a_metre(walking, goal):
    session, _ = walking
    g = GOALS[goal]
    r = session.walk_to(g.x, g.y, g.yaw)
    _within_bounds(r)


def test_a_60_n_lateral_push_in_single_support_does_not_fell_the_robot(walking):
    session, _ = walking
    g = GOALS["push"]
    r = session.walk_to(g.x, g.y, g.yaw, push_newtons=PUSH_NEWTONS)
    assert r["push"]["force"] and abs(math.hypot(*r["push"]["force"][:2]) - PUSH_NEWTONS) < 1e-6
    _within_bounds(r)


def test_refusals_say_why_and_change_nothing(walking):
    session, _ = walking
    c = session.client
    far = c.walk_to(1.0, 0.0, 0.0, step_length=0.5)                 # over max_step_length
    assert not far.success and far.code == MotionState.BEYOND_LIMITS and "max_step_length" in far.message
    wrong = c.footsteps([("left", 0.2, 0.1, 0.0)])                   # a step list while in walk
    assert not wrong.success and wrong.code == MotionState.WRONG_BEHAVIOR and "step" in wrong.message
    bad = c.walk_to(float("nan"), 0.0, 0.0)
    assert not bad.success and bad.code == MotionState.INVALID_REQUEST
    ok = c.walk_to(0.3, 0.0, 0.0)
    assert ok.success, ok.message
    busy = c.walk_to(0.3, 0.0, 0.0)
    assert not busy.success and busy.code == MotionState.WALKING
    leave = c.set_behavior("stand")
    assert not leave.success and leave.code == MotionState.WALKING and c.motion_state.behavior == "walk"
    status = c.wait_walk(ok.plan_id)
    assert status.state == status.DONE
    c.request_behavior("stand")
    assert c.walk_to(0.3, 0.0, 0.0).code == MotionState.WRONG_BEHAVIOR


def test_steps_a_6_step_explicit_list(walking):
    session, _ = walking
    _behavior(session, "step")
    too_long = session.client.footsteps([("left", 0.5, 0.1, 0.0)])
    assert not too_long.success and too_long.code == MotionState.BEYOND_LIMITS
    r = session.footsteps(SIX_STEPS)
    _within_bounds(r)
    assert r["steps"] == len(SIX_STEPS)


def test_walk_manipulate_keeps_the_teleoperated_arm_on_its_targets(walking):
    session, _ = walking
    c = session.client
    _behavior(session, "stand_manipulate")
    session.arm_target = MANIPULATE_ARM
    c.move_posture({n: NOMINAL_STANCE[n] for n in MANIPULATE_ARM}, MANIPULATE_ARM, 2.0)
    c.wait_sim(1.0)
    c.request_behavior("walk_manipulate")
    c.wait_sim(0.3)
    r = session.walk_to(GOALS["manipulate"].x, 0.0, 0.0)
    _within_bounds(r)
    assert r["arm_max_error_deg"] <= ARM_TOLERANCE_DEG, r
