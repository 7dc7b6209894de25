"""The behavior machine: Table 3.1 of the thesis and the legal behavior changes (3.2.1, 4.3.2).

Behavior ids are snake_case versions of the thesis names ("Stand Manipulate" -> "stand_manipulate").
The behavior dictates the state of the other three machines (locomotion, manipulation, attention)
exactly as Table 3.1; the transition table below says which changes are legal and how.
"""
from __future__ import annotations

from dataclasses import dataclass

# Table 3.1: behavior -> (locomotion, manipulation, attention)
TABLE_3_1: dict[str, tuple[str, str, str]] = {
    "fall":                   ("fall",          "slave",            "slave"),
    "freeze":                 ("ready",         "slave",            "slave"),
    "freeze_manipulate":      ("ready",         "joint_teleop",     "look"),
    "get_up":                 ("get_up",        "slave",            "slave"),
    "idle":                   ("idle",          "slave",            "slave"),
    "multi_contact":          ("multi_contact", "multi_contact",    "look"),
    "soft_stop":              ("stand",         "joint_teleop",     "look"),
    "stand":                  ("stand",         "slave",            "look"),
    "stand_cartesian_teleop": ("stand",         "cartesian_teleop", "look"),
    "stand_manipulate":       ("stand",         "joint_teleop",     "look"),
    "stand_prep":             ("prep",          "slave",            "slave"),
    "step":                   ("step",          "slave",            "look"),
    "step_manipulate":        ("step",          "joint_teleop",     "look"),
    "walk":                   ("walk",          "slave",            "look"),
    "walk_manipulate":        ("walk",          "joint_teleop",     "look"),
}
BEHAVIORS: tuple[str, ...] = tuple(TABLE_3_1)

# Behaviors whose motion is not built: refused, never faked.
NOT_SUPPORTED: dict[str, str] = {
    "get_up": "getting up from the ground needs a get-up motion, which is not built",
}

# Behaviors in which the locomotion machine walks (walk_to) or steps (an explicit footstep list).
WALKING: frozenset[str] = frozenset({"walk", "walk_manipulate"})
STEPPING: frozenset[str] = frozenset({"step", "step_manipulate"})

# Behaviors in which the momentum controller is not active: the robot is in joint hold.
JOINT_HOLD: frozenset[str] = frozenset({"stand_prep", "idle", "fall"})

# How a legal change is made (the values of TRANSITIONS[from][to]):
REQUEST = "request"            # set_behavior, no condition
STABLE = "stable"              # set_behavior, needs a fresh state estimate with the DCM inside the
                               #   support polygon and the base upright
STABLE_STAND = "stable_stand"  # as STABLE, and the robot has stood for min_stand_time (3.2.1:
                               #   complex states begin from a stable stance)
HAND_CONTACT = "hand_contact"  # only by set_contact(hand, in_contact=True), with that hand still (4.3.2)
DELOAD = "deload"              # set_behavior (or releasing the last hand) deloads every hand first,
                               #   then the change happens (4.3.2)
DETECTION = "detection"        # only by fall detection, never by request

# The transition table: from -> {to: how}. Anything not listed is illegal. Staying in the current
# behavior is always a legal no-op. Rows of not-supported behaviors say where they would lead once
# built; they cannot be entered today.
_ALL_FALL = {"fall": DETECTION}
TRANSITIONS: dict[str, dict[str, str]] = {
    # joint hold states
    "stand_prep": {"stand": STABLE, "idle": REQUEST, **_ALL_FALL},
    "idle": {"stand_prep": REQUEST, **_ALL_FALL},
    "fall": {"get_up": REQUEST, "idle": REQUEST, "stand_prep": REQUEST},
    # balancing on the feet
    "stand": {"stand_manipulate": STABLE_STAND, "stand_cartesian_teleop": STABLE_STAND,
              "freeze": REQUEST, "soft_stop": REQUEST, "stand_prep": REQUEST,
              "walk": STABLE, "step": STABLE, **_ALL_FALL},
    "stand_manipulate": {"stand": REQUEST, "stand_cartesian_teleop": REQUEST,
                         "multi_contact": HAND_CONTACT, "freeze_manipulate": REQUEST,
                         "soft_stop": REQUEST, "walk_manipulate": STABLE,
                         "step_manipulate": STABLE, **_ALL_FALL},
    "stand_cartesian_teleop": {"stand": REQUEST, "stand_manipulate": REQUEST,
                               "freeze": REQUEST, "soft_stop": REQUEST, **_ALL_FALL},
    "multi_contact": {"stand_manipulate": DELOAD, **_ALL_FALL},
    "freeze": {"stand": REQUEST, **_ALL_FALL},
    "freeze_manipulate": {"stand_manipulate": REQUEST, "freeze": REQUEST, **_ALL_FALL},
    "soft_stop": {"stand": REQUEST, "stand_manipulate": REQUEST, **_ALL_FALL},
    # walking and stepping: left only while standing between walks (the manager refuses while one runs,
    # except between a behavior and its _manipulate twin: the legs go on)
    "walk": {"stand": REQUEST, "walk_manipulate": REQUEST, "soft_stop": REQUEST,
             "freeze": REQUEST, **_ALL_FALL},
    "walk_manipulate": {"stand_manipulate": REQUEST, "walk": REQUEST, "soft_stop": REQUEST,
                        "freeze_manipulate": REQUEST, **_ALL_FALL},
    "step": {"stand": REQUEST, "soft_stop": REQUEST, "freeze": REQUEST, **_ALL_FALL},
    "step_manipulate": {"stand_manipulate": REQUEST, "step": REQUEST, "soft_stop": REQUEST,
                        "freeze_manipulate": REQUEST, **_ALL_FALL},
    # not supported yet (unreachable)
    "get_up": {"stand": STABLE, "idle": REQUEST, **_ALL_FALL},
}


def normalize_behavior(name) -> str:
    """'Stand Manipulate', 'stand-manipulate' -> 'stand_manipulate'. Raises ValueError if unknown."""
    if not isinstance(name, str):
        raise ValueError(f"behavior must be a string, got {type(name).__name__}")
    key = "_".join(name.strip().lower().replace("-", " ").split())
    if key not in TABLE_3_1:
        raise ValueError(f"unknown behavior {name!r}; known behaviors: {', '.join(BEHAVIORS)}")
    return key


@dataclass(frozen=True)
class TransitionCheck:
    """Result of looking a change up in the table: legal, how it is made, and why not if illegal."""

    legal: bool
    how: str
    reason: str


def check_transition(frm: str, to: str) -> TransitionCheck:
    """Whether `frm` -> `to` is in the transition table (conditions are checked by the manager)."""
    if frm not in TABLE_3_1 or to not in TABLE_3_1:
        bad = frm if frm not in TABLE_3_1 else to
        return TransitionCheck(False, "", f"unknown behavior {bad!r}")
    if frm == to:
        return TransitionCheck(True, "noop", f"already in {to}")
    how = TRANSITIONS[frm].get(to)
    if how is None:
        legal = ", ".join(t for t, h in TRANSITIONS[frm].items() if h != DETECTION) or "none"
        return TransitionCheck(False, "", f"illegal transition {frm} -> {to}; from {frm} the legal "
                                          f"requests are: {legal}")
    return TransitionCheck(True, how, "")


class BehaviorMachine:
    """Holds the current behavior and when it was entered (s)."""

    def __init__(self, initial: str = "stand_prep", t: float | None = None):
        initial = normalize_behavior(initial)
        if initial in NOT_SUPPORTED or initial in ("fall", "multi_contact") or initial in WALKING | STEPPING:
            raise ValueError(f"initial behavior must be one that can be entered directly, got {initial!r}")
        self.state = initial
        self.entered_at = t

    def modes(self) -> tuple[str, str, str]:
        """(locomotion, manipulation, attention) of the current behavior (Table 3.1)."""
        return TABLE_3_1[self.state]

    def enter(self, behavior: str, t: float | None) -> None:
        self.state = behavior
        self.entered_at = t
