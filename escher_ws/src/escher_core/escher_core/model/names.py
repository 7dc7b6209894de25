"""The robot's vocabulary, written once: contacts, sides, frames and joint groups of ESCHER.

Every module, message field and service field that names a contact uses these names:

    left_foot, right_foot, left_hand, right_hand

A side is "left" or "right"; a URDF name carries its side as the prefix "l_" / "r_". A contact
frame's z axis is the contact normal (docs/architecture.md): the soles `l_sole`, `r_sole` and the
palm pads `l_palm`, `r_palm`.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

SIDES: tuple[str, ...] = ("left", "right")
PREFIX: dict[str, str] = {"left": "l", "right": "r"}       # side -> URDF name prefix

FEET: tuple[str, ...] = ("left_foot", "right_foot")
HANDS: tuple[str, ...] = ("left_hand", "right_hand")
CONTACTS: tuple[str, ...] = FEET + HANDS

SIDE_OF: dict[str, str] = {c: c.split("_", 1)[0] for c in CONTACTS}   # contact -> side

# frames: URDF link names (what a message's frame_id names; tf has a frame per link)
WORLD_FRAME = "world"
BASE_FRAME = "pelvis"
IMU_FRAME = "pelvis_imu"
HEAD_FRAME = "head"          # the head link: x forward (the gaze of Look), on the neck_pitch axis
CHEST_FRAME = "chest"        # the neck's parent link (Look's reach is checked in its frame)
SHOULDER_FRAMES: dict[str, str] = {"left_hand": "l_shoulder_pitch", "right_hand": "r_shoulder_pitch"}
CONTACT_FRAMES: dict[str, str] = {"left_foot": "l_sole", "right_foot": "r_sole",
                                  "left_hand": "l_palm", "right_hand": "r_palm"}
ANKLE_FT_FRAMES: dict[str, str] = {"left_foot": "l_ankle_ft", "right_foot": "r_ankle_ft"}
# the tangential axes of a contact frame, by name (a friction estimate slides the hand along one)
TANGENTIAL_AXES: dict[str, tuple[float, float, float]] = {"x": (1.0, 0.0, 0.0), "-x": (-1.0, 0.0, 0.0),
                                                          "y": (0.0, 1.0, 0.0), "-y": (0.0, -1.0, 0.0)}
HAND_LINKS: dict[str, str] = {"left_hand": "l_hand", "right_hand": "r_hand"}

# joint groups, by the URDF joint names' parts (docs/architecture.md lists the 38 joints)
LEG_JOINT_PARTS: tuple[str, ...] = ("hip", "knee", "ankle")
ARM_JOINT_PARTS: tuple[str, ...] = ("shoulder", "elbow", "wrist", "finger", "thumb")
NECK_JOINTS: tuple[str, ...] = ("neck_yaw", "neck_pitch")


def foot(side: str) -> str:
    """The foot contact of a side ("left" -> "left_foot")."""
    return f"{check_side(side)}_foot"


def hand(side: str) -> str:
    """The hand contact of a side ("right" -> "right_hand")."""
    return f"{check_side(side)}_hand"


def check_side(side: str) -> str:
    """`side` if it is "left" or "right"; ValueError listing the accepted names otherwise."""
    if side not in SIDES:
        raise ValueError(f"unknown side {side!r}; accepted: {', '.join(SIDES)}")
    return side


def check_contact(name: str, accepted: Sequence[str] = CONTACTS, what: str = "contact") -> str:
    """`name` if it is one of `accepted`; ValueError naming it and listing the accepted names.

    `what` names the role in the message ("contact", "hand", "foot")."""
    if name not in accepted:
        raise ValueError(f"unknown {what} {name!r}; accepted: {', '.join(accepted)}")
    return name


def check_hand(name: str) -> str:
    """`name` if it is a hand contact (left_hand, right_hand); ValueError otherwise."""
    return check_contact(name, HANDS, "hand")


def is_leg_joint(joint: str) -> bool:
    return any(part in joint for part in LEG_JOINT_PARTS)


def leg_mask(joint_names: Sequence[str]) -> np.ndarray:
    """Boolean mask of the leg joints (hips, knees, ankles) in `joint_names`."""
    return np.array([is_leg_joint(n) for n in joint_names], dtype=bool)


def arm_mask(joint_names: Sequence[str], side: str) -> np.ndarray:
    """Boolean mask of one arm's joints (shoulder to fingers) in `joint_names`."""
    prefix = PREFIX[check_side(side)] + "_"
    return np.array([n.startswith(prefix) and any(p in n for p in ARM_JOINT_PARTS)
                     for n in joint_names], dtype=bool)
