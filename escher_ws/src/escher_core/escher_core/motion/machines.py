"""The locomotion, manipulation and attention machines (thesis 3.2.1, Table 3.1).

Their state is dictated by the behavior machine; each machine checks that it is only put in one of
its own states. The manipulation machine also owns the hand task weights of 4.3.2: in its
multi_contact state a hand in contact has its task weight raised with its loading.
"""
from __future__ import annotations

from escher_core.locomotion.walker import GAIT_PHASES, STANDING
from escher_core.motion.behavior import TABLE_3_1


class _Machine:
    STATES: tuple[str, ...] = ()
    name = "machine"

    def __init__(self, state: str):
        self.state = ""
        self.enter(state)

    def enter(self, state: str) -> None:
        if state not in self.STATES:
            raise ValueError(f"{self.name} machine has no state {state!r}; states: {', '.join(self.STATES)}")
        self.state = state


class LocomotionMachine(_Machine):
    """Whether and how the whole-body controller balances: prep/idle/fall are joint hold. In walk and
    step its phase follows the walk (standing, double support, single support left/right,
    stopping: motion.walking); standing otherwise."""

    STATES = tuple(sorted({row[0] for row in TABLE_3_1.values()}))
    PHASES = GAIT_PHASES
    name = "locomotion"
    phase = STANDING

    @property
    def controller_active(self) -> bool:
        return self.state not in ("prep", "idle", "fall")


class ManipulationMachine(_Machine):
    """What the arms do: slaved to the controller, teleoperated, or multi-contact support."""

    STATES = tuple(sorted({row[1] for row in TABLE_3_1.values()}))
    name = "manipulation"

    def hand_task_weight(self, loading: float, free_weight: float, contact_weight: float) -> float:
        """Task weight scale of one hand (4.3.2): raised from free to contact with its loading in [0, 1]."""
        if self.state != "multi_contact":
            return free_weight
        s = min(max(loading, 0.0), 1.0)
        return free_weight + (contact_weight - free_weight) * s


class AttentionMachine(_Machine):
    """What the head does: slaved, or look (teleoperable)."""

    STATES = tuple(sorted({row[2] for row in TABLE_3_1.values()}))
    name = "attention"
