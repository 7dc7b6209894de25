"""Hand force without a hand sensor: thesis eq. 5.3 (paper eq. 13).

    f_hand = hand_T_cog ( M (xdd_cog - g) - cog_T_foot,l f_foot,l - cog_T_foot,r f_foot,r )

Forces only (the estimator needs F_T and F_N at the palm). Conventions:
- g = (0, 0, -9.81) m/s^2 in the world; M the robot's total mass (kg);
- the ankle sensors read the wrench the foot side exerts on the leg (escher_core.sim.sensors);
  the ground force on a standing (unaccelerated) foot is then f_foot = R_s f_s - m_foot g;
- the result is the force the surface exerts on the hand, in the palm contact frame (z = contact
  normal from the pad into the hand, so F_N = f_z > 0).
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from escher_core.gravity import GRAVITY


def mass_below_frame(urdf: str | Path, frame: str) -> float:
    """Total mass (kg) of the frame link `frame` and its subtree: what a sensor there carries."""
    root = ET.parse(urdf).getroot()
    masses = {link.get("name"): float(link.find("inertial/mass").get("value"))
              if link.find("inertial/mass") is not None else 0.0 for link in root.iter("link")}
    if frame not in masses:
        raise ValueError(f"{urdf} has no link '{frame}'")
    children: dict[str, list[str]] = {}
    for j in root.iter("joint"):
        children.setdefault(j.find("parent").get("link"), []).append(j.find("child").get("link"))
    total, stack = 0.0, [frame]
    while stack:
        link = stack.pop()
        total += masses.get(link, 0.0)
        stack.extend(children.get(link, []))
    return total


def ground_force_on_foot(sensor_force: np.ndarray, sensor_rotation: np.ndarray, foot_mass: float) -> np.ndarray:
    """World ground force on a static foot (N) from its ankle sensor force (sensor frame, N)."""
    return sensor_rotation @ sensor_force - foot_mass * GRAVITY


def hand_force_world(mass: float, com_acceleration: np.ndarray, foot_forces: list[np.ndarray]) -> np.ndarray:
    """Eq. 5.3 in world axes: the one unknown external force, M (xdd_cog - g) - sum f_foot (N)."""
    return mass * (np.asarray(com_acceleration) - GRAVITY) - np.sum(foot_forces, axis=0)


def to_contact_frame(force_world: np.ndarray, contact_rotation: np.ndarray) -> np.ndarray:
    """hand_T_cog: a world force expressed in the contact frame (rotation R: contact -> world)."""
    return contact_rotation.T @ force_world
