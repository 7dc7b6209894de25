"""The thesis's support-region cases (Fig. 5.1 b-d, Fig. 5.14) on ESCHER's own geometry.

The thesis states (5.5): both feet side by side, the pivot at the feet's tip r_B = (0, 0, 0), the
left hand on a wall at r_E = (0.4, 0.4, 1.2) m pushing in the wall's normal and able to pull along
x and z (so the wall's normal is along y: the wall pushes the robot towards -y); 150 N "maximum
net applicable force" at the hand; mu_s 0.2, 0.481 and 0.5. It leaves open what is taken here
from ESCHER (`ASSUMPTIONS` lists each for the command's output):
- the soles: RobotModel's sole rectangles (robot_description/escher.urdf) at the NOMINAL_STANCE
  spacing, toes on the line x = 0 (the thesis's B);
- the palm: the URDF's palm pad rectangle, its frame x along the world x, y along the world z;
- the mass: the URDF's (77 kg);
- the feet's friction: the controller's (config/momentum_controller.yaml, friction.left_foot);
- the 150 N: a limit on the hand's normal force (eq. 5.9's F_N), not on the net force;
- Fig. 5.1 has no stated geometry or force: the Fig. 5.14 pose and the 150 N limit are used.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from escher_core.model.names import CONTACT_FRAMES, foot, hand
from escher_core.support.body import SupportBody
from escher_core.support.contacts import SupportContact

HAND_POSITION = (0.4, 0.4, 1.2)     # m, r_E of thesis 5.5
HAND_RPY = (np.pi / 2, 0.0, 0.0)    # frame z = -y world (the wall pushes towards -y), x = x, y = z
HAND_FORCE = 150.0                  # N, thesis 5.5
THESIS_HAND = hand("left")


@lru_cache(maxsize=1)
def escher_geometry() -> dict:
    """ESCHER's sole and palm half extents (m), sole spacing in NOMINAL_STANCE, mass (kg), feet mu."""
    from escher_core.control.config import ControllerConfig
    from escher_core.model import RobotModel
    from escher_core.model.postures import NOMINAL_STANCE, posture_vector

    model = RobotModel()
    q = model.neutral_q()
    q[7:] = posture_vector(NOMINAL_STANCE, model.joint_names)
    model.update_kinematics(q, np.zeros(model.nv))
    sole = model.frame_placement(CONTACT_FRAMES[foot("left")])[0] - \
        model.frame_placement(CONTACT_FRAMES[foot("right")])[0]
    body = SupportBody.from_model(model)
    friction = ControllerConfig.load().friction
    return {"foot_half_extents": body.half_extents[foot("left")],
            "palm_half_extents": body.half_extents[THESIS_HAND],
            "sole_spacing": float(abs(sole[1])), "mass": body.mass,
            "foot_mu": float(getattr(friction, foot("left")))}


def escher_mass() -> float:
    """ESCHER's mass (kg), the URDF's."""
    return escher_geometry()["mass"]


def feet_contacts(foot_mu: float | None = None) -> list[SupportContact]:
    """Both soles side by side, toes on x = 0, at ESCHER's stance spacing (the thesis's B)."""
    g = escher_geometry()
    a, b = g["foot_half_extents"]
    mu = g["foot_mu"] if foot_mu is None else foot_mu
    return [SupportContact.from_rpy(foot(side), (-a, sign * g["sole_spacing"] / 2, 0.0), (0, 0, 0),
                                    (a, b), mu)
            for side, sign in (("left", 1.0), ("right", -1.0))]


def wall_hand(mu: float, max_normal_force: float | None = HAND_FORCE) -> SupportContact:
    """The left palm pad on the wall at r_E (thesis 5.5)."""
    return SupportContact.from_rpy(THESIS_HAND, HAND_POSITION, HAND_RPY,
                                   escher_geometry()["palm_half_extents"], mu, max_normal_force)


def fig_5_14_contacts(hand_mu: float, hand_force: float | None = HAND_FORCE,
                      foot_mu: float | None = None) -> list[SupportContact]:
    """The Fig. 5.14 stance: both feet and the left hand on the wall."""
    return feet_contacts(foot_mu) + [wall_hand(hand_mu, hand_force)]


ASSUMPTIONS = (
    "pose (thesis 5.5): feet side by side, toes on x = 0 (r_B = 0), left palm on a wall at "
    "r_E = (0.4, 0.4, 1.2) m whose normal is -y (the hand pulls along x and z)",
    "feet (not stated in the thesis): ESCHER's sole rectangles from robot_description/escher.urdf, "
    "{fx:.2f} x {fy:.2f} m, centres {sp:.2f} m apart (NOMINAL_STANCE)",
    "palm (not stated): the URDF's palm pad, {px:.2f} x {py:.2f} m, frame x = world x",
    "mass: {m:.1f} kg (the URDF's); g = 9.81 m/s^2",
    "feet friction (not stated): mu {fmu:g}, the controller's (config/momentum_controller.yaml)",
    "hand force (the thesis's '150 N maximum net applicable force'): taken as the normal force "
    "limit, eq. 5.9's F_N; the controller's own limit is the sum of rho (net force along a pyramid "
    "edge)",
    "Fig. 5.1 (no geometry, force or feet friction stated; mu_s = infinity): the Fig. 5.14 pose "
    "and the 150 N normal limit",
    "friction: the thesis reasons with the cone (F_T <= mu F_N in any direction); the exact "
    "columns use the inner pyramid (0.71 to 1 times the cone's tangential force by direction, the "
    "controller's) and the outer one (1 to 1.41 times): the cone's region lies between them",
    "thesis method: the feet polygon moved by eq. 5.8 (normal force) and eq. 5.9 (tangential, "
    "forward past the toes only); Fig. 5.1 d: the hull of feet and hand (its caption)",
)


def assumptions() -> list[str]:
    """ASSUMPTIONS with ESCHER's numbers filled in."""
    g = escher_geometry()
    fa, pa = g["foot_half_extents"], g["palm_half_extents"]
    values = dict(fx=2 * fa[0], fy=2 * fa[1], sp=g["sole_spacing"], px=2 * pa[0], py=2 * pa[1],
                  m=g["mass"], fmu=g["foot_mu"])
    return [a.format(**values) for a in ASSUMPTIONS]
