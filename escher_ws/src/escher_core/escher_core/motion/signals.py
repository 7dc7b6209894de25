"""What goes into the motion manager each tick and what comes out of it (no rclpy).

Hands are keyed by their contact names (left_hand, right_hand: escher_core.model.names).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from escher_core.motion.codes import MotionCode


@dataclass
class MotionInputs:
    """What the caller computes from joint states, odometry and kinematics for one tick.

    dcm: DCM (x, y[, z]) in the world, m. com: CoM (x, y[, z]) in the world, m. contact_frames:
    {contact: (position (3,), rotation (3, 3))} of every contact frame (soles, palms) in the world,
    m (z: the contact normal). hand_speeds: linear speed of each palm frame in the world {hand:
    m/s}. base_orientation: pelvis quaternion x y z w. sole_poses: {side: (x, y, z, yaw)} of the
    sole frames (m, rad). joint_names, joint_positions (rad): the joint state. frames: {frame:
    (position, rotation)} of teleop.FRAMES; neck_limits: {joint: (lower, upper)} rad. walk_status:
    the momentum controller's last locomotion.runner.WalkStatus. Missing or non-finite values count
    as unknown.
    """

    dcm: object = None
    com: object = None
    contact_frames: dict | None = None
    hand_speeds: dict | None = None
    base_orientation: object = None
    sole_poses: dict | None = None
    joint_names: object = None
    joint_positions: object = None
    frames: dict | None = None
    neck_limits: dict | None = None
    walk_status: object = None


@dataclass(frozen=True)
class HandSetpoint:
    """What the controller gets for one hand: normal force (N) along the palm contact normal z,
    contact weight in [0, 1], and the hand task weight scale in [0, 1]."""

    hand: str
    in_contact: bool
    phase: str
    normal_force: float
    target_force: float
    weight: float
    task_weight: float

    @classmethod
    def of(cls, hand: str, load, task_weight) -> "HandSetpoint":
        """The setpoint of `hand` from its HandLoad (None: free); task_weight(w) is its task scale."""
        if load is None:
            return cls(hand, False, "free", 0.0, 0.0, 0.0, task_weight(0.0))
        return cls(hand, True, load.phase, load.force, load.target_force, load.weight, task_weight(load.weight))

    @property
    def force(self) -> tuple[float, float, float]:
        """Desired force in the palm contact frame (N): (0, 0, F_N)."""
        return (0.0, 0.0, self.normal_force)


@dataclass(frozen=True)
class MotionOutput:
    t: float | None
    behavior: str
    locomotion: str
    manipulation: str
    attention: str
    controller_active: bool               # False: joint hold (stand_prep, idle, fall)
    contacts: dict                        # ContactSet: {"left_foot": 1.0, ..., "right_hand": w}
    hands: dict                           # {"left_hand": HandSetpoint, "right_hand": HandSetpoint}
    slip_safeguard_suspended: bool
    message: str                          # why the last transition happened
    code: MotionCode = MotionCode.STARTED  # ... as a code (MotionState.code)
    events: tuple = field(default_factory=tuple)   # MotionEvents of this tick
    gait_phase: str = "standing"          # the locomotion machine's phase (locomotion.walker.GAIT_PHASES)
    plan_id: int = 0                      # the last walk or step list
    steps_done: int = 0
    steps_planned: int = 0
    footstep_plan: object = None          # motion.walking.PlannedWalk: the walk the controller runs
    hand_poses: dict = field(default_factory=dict)   # hand -> teleop.HandPoseCommand
    look: object = None                   # teleop.LookCommand
    posture: object = None                # teleop.PostureCommand (the last one) or None

    @property
    def hand_contacts(self) -> dict:
        """{hand: contact weight} of the hands in contact (for MotionState)."""
        return {h: s.weight for h, s in self.hands.items() if s.in_contact}
