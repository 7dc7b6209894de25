"""The benchmarks' standing + hand-on-box closed loop (shared by bench_controller.py, qp_dump.py).

    loop = hand_on_box_loop()      # ClosedLoop, the controller active, right hand loaded (15 N)
    res = loop.tick()              # one controller step + one PyBullet step (1 kHz)

The robot stands in config/scenario_box.yaml with the right palm on the box top (the hand-on-box
posture): 0.3 s of joint hold, the controller takes over, the right hand's contact weight ramps
to 1 over 0.4 s, then a 15 N normal-force setpoint on the palm, 0.2 s to settle. From then on
every tick is a warm-started QP with two feet and the right hand in contact, as in operation.
This is the only module of tools/ that builds the simulator for a controller benchmark.
"""
from __future__ import annotations

from escher_comms.hardware import EscherWorld
from escher_core.control import MomentumController
from escher_core.control.sim_loop import ClosedLoop
from escher_core.model.names import hand
from escher_core.model.postures import HAND_ON_BOX

HAND_SIDE = "right"
HAND = hand(HAND_SIDE)            # right_hand
NORMAL_FORCE = 15.0               # N, palm-frame z setpoint of the hand


def hand_on_box_loop(physics_rate: float = 1000.0) -> ClosedLoop:
    """A settled closed loop: two feet and the right hand in contact, 15 N on the palm."""
    world = EscherWorld("box", physics_rate=physics_rate)
    world.reset("hand_on_box")
    ctrl = MomentumController()
    ctrl.set_posture_reference("hand_on_box")
    loop = ClosedLoop(world, ctrl, hold_target=HAND_ON_BOX)
    loop.hold(0.3)
    loop.handover()
    ramp = int(round(0.4 / world.dt))
    loop.run(0.5, before_tick=lambda k: ctrl.set_contact_weights({HAND: min(1.0, (k + 1) / ramp)}))
    ctrl.set_hand_wrench(HAND, [0.0, 0.0, NORMAL_FORCE])
    loop.run(0.2)
    return loop
