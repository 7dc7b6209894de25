"""What the teleoperation rows of Table 3.1 make the motion manager ask of the controller
(motion/teleop.py): Cartesian teleop a hand pose, Look a head point, Freeze the current posture,
Soft Stop a move of the arms to the safe posture and then Stand. The inputs come from the real
model (MotionKinematics) at the nominal stance."""
from __future__ import annotations

import math

import numpy as np
import pytest

from escher_core.model.names import CONTACT_FRAMES, arm_mask
from escher_core.model.postures import NOMINAL_STANCE, posture_vector
from escher_core.motion import MotionCode, MotionConfig, MotionManager
from escher_core.motion.kinematics import MotionKinematics
from escher_core.rotations import matrix_to_quat
from tests.core.motion.support import DT, ok


@pytest.fixture(scope="module")
def kin():
    return MotionKinematics()


def standing(kin, arm=None):
    q = kin.model.neutral_q()
    q[2] = 0.984
    q[7:] = posture_vector({**NOMINAL_STANCE, **(arm or {})}, kin.joint_names)
    return kin.inputs(q, np.zeros(kin.model.nv))


class Run:
    def __init__(self, kin, *path, arm=None):
        self.mm, self.t, self.inp = MotionManager(MotionConfig.load()), 0.0, standing(kin, arm)
        self.run(0.05)
        for b in path:
            ok(self.mm.request_behavior(b))
            self.run(0.6)

    def run(self, duration: float):
        outs = []
        for _ in range(int(round(duration / DT))):
            self.t = round(self.t + DT, 9)
            outs.append(self.mm.tick(self.t, self.inp))
        return outs


def palm(inp, hand="right_hand"):
    return inp.frames[CONTACT_FRAMES[hand]]


def test_cartesian_teleop_targets_go_to_the_hand_pose_task(kin):
    r = Run(kin, "stand", "stand_cartesian_teleop")
    p, R = palm(r.inp)
    target = p + [0.10, 0.05, 0.10]
    reply = r.mm.hand_pose_target(target, matrix_to_quat(R))
    assert reply.success, reply
    cmd = r.mm.output().hand_poses["right_hand"]
    assert cmd.active and np.allclose(cmd.position, target) and cmd.serial > 0
    assert cmd.duration == pytest.approx(max(1.0, np.linalg.norm([0.1, 0.05, 0.1]) / 0.2))
    # the same target in the pelvis frame lands on the same world point
    pb, Rb = r.inp.frames["pelvis"]
    ok(r.mm.hand_pose_target(Rb.T @ (target - pb), matrix_to_quat(Rb.T @ R), "pelvis"))
    np.testing.assert_allclose(r.mm.output().hand_poses["right_hand"].position, target, atol=1e-9)
    # leaving the behavior releases the task and holds the arm where it is
    ok(r.mm.request_behavior("stand"))
    out = r.mm.output()
    assert not out.hand_poses["right_hand"].active
    arm = arm_mask(kin.joint_names, "right")
    assert set(out.posture.names) == {n for n, m in zip(kin.joint_names, arm) if m} and out.posture.duration == 0.0


@pytest.mark.parametrize("behavior,make,code,words", [
    ("stand", lambda p, R: (p, matrix_to_quat(R)), MotionCode.WRONG_BEHAVIOR, "stand_cartesian_teleop"),
    ("stand_cartesian_teleop", lambda p, R: (p + [1.0, 0.0, 0.0], matrix_to_quat(R)), MotionCode.OUT_OF_REACH,
     "max_hand_reach"),
    ("stand_cartesian_teleop", lambda p, R: (p, [0.0, 0.0, 0.0, 2.0]), MotionCode.INVALID_REQUEST, "unit quaternion"),
    ("stand_cartesian_teleop", lambda p, R: ([math.nan, 0, 0], matrix_to_quat(R)), MotionCode.INVALID_REQUEST, "finite"),
])
def test_bad_hand_targets_are_dropped_with_the_reason(kin, behavior, make, code, words):
    r = Run(kin, "stand", behavior)
    before = r.mm.output()
    reply = r.mm.hand_pose_target(*make(*palm(r.inp)))
    assert not reply.success and reply.code == code and words in reply.message
    assert r.mm.output() == before
    reply = r.mm.hand_pose_target(*make(*palm(r.inp))[:1], [0, 0, 0, 1], "l_foot")
    assert not reply.success


def test_look_points_the_head_within_the_neck_range(kin):
    r = Run(kin, "stand")
    head = r.inp.frames["head"][0]
    ok(r.mm.look_at(head + [2.0, 1.0, -0.5]))
    look = r.mm.output().look
    assert look.active and np.allclose(look.point, head + [2.0, 1.0, -0.5])
    behind = r.mm.look_at(head + [-2.0, 0.1, 0.0])
    assert behind.code == MotionCode.OUT_OF_REACH and "neck_yaw" in behind.message
    ok(r.mm.request_behavior("freeze"))                   # the attention machine slaves the head
    assert not r.mm.output().look.active
    assert r.mm.look_at(head + [2.0, 0.0, 0.0]).code == MotionCode.WRONG_BEHAVIOR


def test_freeze_holds_the_current_posture_at_once(kin):
    arm = {"r_shoulder_pitch": -0.5, "r_elbow_pitch": -1.1}
    r = Run(kin, "stand", arm=arm)
    ok(r.mm.request_behavior("freeze"))
    cmd = r.mm.output().posture
    assert cmd.duration == 0.0 and list(cmd.names) == kin.joint_names
    np.testing.assert_allclose(cmd.positions, r.inp.joint_positions)
    assert dict(zip(cmd.names, cmd.positions))["r_shoulder_pitch"] == pytest.approx(-0.5)


def test_soft_stop_moves_the_arms_to_the_safe_posture_then_stands(kin):
    arm = {"r_shoulder_pitch": -0.9, "r_elbow_pitch": -1.4}
    r = Run(kin, "stand", "stand_manipulate", arm=arm)
    ok(r.mm.request_behavior("soft_stop"))
    cmd = r.mm.output().posture
    goal = dict(zip(cmd.names, cmd.positions))
    assert goal["r_shoulder_pitch"] == NOMINAL_STANCE["r_shoulder_pitch"] and "l_knee" not in goal
    assert cmd.duration == pytest.approx(max(1.0, 1.0 / 0.5))     # the elbow moves 1.0 rad at 0.5 rad/s
    outs = r.run(cmd.duration + 0.4)
    assert {o.behavior for o in outs} == {"soft_stop"}
    outs = r.run(0.2)
    assert outs[-1].behavior == "stand" and outs[-1].code == MotionCode.SOFT_STOP_DONE
