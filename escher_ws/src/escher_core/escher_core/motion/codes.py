"""Machine-readable outcomes of the motion manager: why a request was answered as it was, and
why the motion state changed. The `code` of SetBehavior and SetContact responses and of
MotionState; the constants of escher_interfaces/msg/MotionState.msg carry the same values (a test
compares them). A caller decides on the code, never on the wording of the message beside it.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum


class MotionCode(IntEnum):
    OK = 0                     # the request is done or under way
    # refusals (nothing changed)
    INVALID_REQUEST = 1        # a malformed value (behavior, hand, in_contact, normal_force)
    NOT_SUPPORTED = 2          # a behavior whose motion is not built (get_up)
    ILLEGAL_TRANSITION = 3     # not in the transition table from the current behavior
    DETECTION_ONLY = 4         # fall is entered by detection, never by request
    NO_STATE_ESTIMATE = 5      # no fresh DCM, CoM, support region or hand velocity yet: retry later
    NOT_STABLE = 6             # the stable-stand condition (3.2.1) does not hold yet: retry later
    NEEDS_CONTACT = 7          # multi_contact is entered by set_contact in stand_manipulate
    WRONG_BEHAVIOR = 8         # the request is not accepted in the current behavior
    LEAVING_MULTI_CONTACT = 9  # the hands are deloading: wait for stand_manipulate
    HAND_DELOADING = 10        # that hand is deloading: wait until it is released
    FORCE_LIMIT = 11           # normal_force over max_normal_force
    HAND_MOVING = 12           # the hand moves faster than the slip threshold: hold it still first
    NOT_IN_CONTACT = 13        # a release of a hand that is not in contact
    BEYOND_LIMITS = 14         # a walk goal or footstep beyond the step limits
    WALKING = 15               # a walk or step list is under way: wait until it ends
    OUT_OF_REACH = 16          # a Cartesian teleop or look target the arm or neck cannot reach
    # what made the motion state change (MotionState.code)
    STARTED = 20
    REQUESTED = 21             # a request changed the behavior or a hand contact
    FALL_DETECTED = 22
    SLIP_DETECTED = 23         # the slip safeguard ended a hand's contact (4.3.2)
    STATE_ESTIMATE_STALE = 24  # the state estimate is too old: the hands are deloaded
    HAND_RELEASED = 25         # a hand deloaded to 0 N and released; the last one ends multi_contact
    TIME_WENT_BACK = 26        # sim time went back (a reset): the ramps hold
    AUTO_STAND = 27            # auto_stand_time reached: stand requested
    COM_OUTSIDE_SUPPORT = 28   # the CoM's ground projection left the support region (com_outside_margin)
    COM_INSIDE_SUPPORT = 29    # ... and is back inside it
    WALK_STARTED = 30          # the controller started a walk or step list
    WALK_DONE = 31             # every step landed and the robot stands
    WALK_FAILED = 32           # the controller did not start a walk or gave it up
    SOFT_STOP_DONE = 33        # the arms reached the safe posture: soft_stop -> stand


# refusals a caller may retry once sim time has passed (the robot settling into a stable stand)
RETRY_LATER = frozenset({MotionCode.NO_STATE_ESTIMATE, MotionCode.NOT_STABLE, MotionCode.WALKING})
# events worth a warning in a log
WARNINGS = frozenset({MotionCode.FALL_DETECTED, MotionCode.SLIP_DETECTED, MotionCode.STATE_ESTIMATE_STALE,
                      MotionCode.WALK_FAILED, MotionCode.INVALID_REQUEST, MotionCode.OUT_OF_REACH,
                      MotionCode.COM_OUTSIDE_SUPPORT})


@dataclass(frozen=True)
class Reply:
    """The answer to a request: success, its code and a message for people."""

    success: bool
    code: MotionCode
    message: str

    @classmethod
    def ok(cls, message: str) -> "Reply":
        return cls(True, MotionCode.OK, message)

    @classmethod
    def refused(cls, code: MotionCode, message: str) -> "Reply":
        return cls(False, code, message)


@dataclass(frozen=True)
class MotionEvent:
    """Something that happened during a tick or a request, with its code."""

    code: MotionCode
    message: str
