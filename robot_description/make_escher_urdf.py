#!/usr/bin/env python3
"""Generate robot_description/escher.urdf, an ESCHER-like humanoid (thesis section 3.1.1).

This script is the source of the URDF: edit it and rerun

    .venv/bin/python robot_description/make_escher_urdf.py

ESCHER (thesis 3.1.1): 38 DoF (6 per leg, 7 per arm, 3 per hand, 6 in torso/neck/head), 1.8 m
tall, 77 kg with batteries in the chest, series-elastic legs, ankle F/T sensors, IMU in the pelvis.
Kinematics and masses below are a plausible stand-in, not ESCHER's CAD.

Conventions
- Every link frame sits on its joint axis and all joint origins but the palms' have zero rotation,
  so with all joints at zero every frame except {l,r}_palm is parallel to the pelvis: x forward,
  y left, z up.
- Palm: the pad covers the palm (-x) face of the hand; the {l,r}_palm frame has z = +x_hand (the
  contact normal, from the pad face into the hand) and x = distal along the hand. With the forearm
  and hand horizontal and pointing forward (HAND_ON_BOX), the palm frame is parallel to the world.
- Axes: yaw = z, pitch = y, roll = x (elbow_roll twists the forearm about its long axis z,
  wrist_yaw turns the hand about x). Pitch > 0 swings a hanging limb backwards, so a bent knee is
  knee > 0 with hip_pitch < 0 and ankle_pitch < 0.
- Only the foot soles and the palm pads have collision shapes (boxes whose contact face is the
  z = 0 plane of the sole / palm frame, the 4 corners (+-a, +-b, 0) are the controller's contact
  points). Nothing else can touch the world or the robot itself.
- Every frame a message names is a link (a ROS frame_id is a link; tf has no fixed-joint frames):
  the soles {l,r}_sole, the palm pads {l,r}_palm, the IMU pelvis_imu and the ankle F/T sensors
  {l,r}_ankle_ft, each on a fixed joint named <frame>_joint (Pinocchio then has one frame of that
  name, the link's). The sole, palm and IMU links carry a 1 g inertia so PyBullet and Pinocchio
  agree on the mass (PyBullet gives a link without <inertial> 1 kg). The F/T sensor links carry
  SENSOR_LINK_MASS, a negligible mass: PyBullet gives a link of mass 0 no inertia, and 1 g there
  would move the model's CoM by 1e-6 m, enough to change a recorded run's offline estimate in its
  last digits.
- The feet below the ankle F/T sensors are light (FOOT_MASS) because a real ankle sensor does not
  see the mass below it: standing, the two sensors read (M - 2*FOOT_MASS)*g.
"""
from __future__ import annotations

import math
from pathlib import Path
from xml.sax.saxutils import quoteattr

TOTAL_MASS = 77.0  # kg, thesis 3.1.1 (battery configuration)
FOOT_MASS = 0.3  # kg below each ankle F/T sensor
FRAME_MASS = 0.001  # kg of each frame link
SENSOR_LINK_MASS = 1e-20  # kg of an ankle F/T sensor link (absorbed exactly in any sum with the foot)

# Sole and palm contact boxes: half lengths a (x), b (y) and thickness t, metres.
SOLE_A, SOLE_B, SOLE_T = 0.11, 0.06, 0.03
PALM_A, PALM_B, PALM_T = 0.04, 0.04, 0.02

# Segment lengths, metres.
HIP_Y = 0.10  # lateral offset of the hip yaw axis from the pelvis origin
HIP_Z = 0.08  # hip yaw joint below the pelvis origin
HIP_ROLL_Z = 0.05  # hip roll/pitch joints below the hip yaw joint
THIGH = 0.40
SHANK = 0.40
ANKLE_FT_Z = 0.04  # ankle F/T sensor below the ankle axes
SOLE_X, SOLE_Z = 0.03, 0.05  # sole centre relative to the F/T sensor frame
TORSO_Z = 0.10  # torso yaw joint above the pelvis origin
TORSO_PITCH_Z = 0.05
SHOULDER_Y, SHOULDER_Z = 0.24, 0.33  # shoulder pitch joint in the chest frame
SHOULDER_ROLL_Y = 0.06
UPPER_ARM_A, UPPER_ARM_B = 0.05, 0.25  # roll->yaw, yaw->elbow pitch
FOREARM_A, FOREARM_B = 0.05, 0.22  # elbow pitch->elbow roll, elbow roll->wrist
HAND = 0.10  # hand length from the wrist axes (distal along -z of the hand)
PALM_X, PALM_Z = 0.025, 0.06  # pad on the hand's -x face, centred 0.06 m beyond the wrist axes
NECK_Z, NECK_PITCH_Z, LIDAR_Z = 0.40, 0.05, 0.15

TORSO_NECK_HEAD = ("torso_yaw", "torso_pitch", "torso_roll", "neck_yaw", "neck_pitch", "lidar_roll")


def box_inertia(m: float, sx: float, sy: float, sz: float) -> tuple[float, float, float]:
    """Principal inertia of a solid box of mass m (kg), sides sx, sy, sz (m): kg m^2."""
    return (m * (sy**2 + sz**2) / 12.0, m * (sx**2 + sz**2) / 12.0, m * (sx**2 + sy**2) / 12.0)


def fmt(v, digits: int = 6) -> str:
    return " ".join(f"{x:.{digits}g}" for x in v)


class Urdf:
    def __init__(self, name: str):
        self.name = name
        self.parts: list[str] = []
        self.masses: dict[str, float] = {}

    def link(self, name, mass, com=(0, 0, 0), size=(0.02, 0.02, 0.02), visual=None, collision=None,
             color="grey"):
        """A link with a solid-box inertia of `size` about `com`; visual/collision: (size, centre)."""
        ixx, iyy, izz = box_inertia(mass, *size)
        s = [f'  <link name="{name}">',
             "    <inertial>",
             f'      <origin xyz="{fmt(com)}" rpy="0 0 0"/>',
             f'      <mass value="{mass:.6g}"/>',
             f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>',
             "    </inertial>"]
        if visual is not None:
            vsize, vc = visual
            s += ["    <visual>", f'      <origin xyz="{fmt(vc)}" rpy="0 0 0"/>',
                  f'      <geometry><box size="{fmt(vsize)}"/></geometry>',
                  f'      <material name="{color}"/>', "    </visual>"]
        if collision is not None:
            csize, cc = collision
            s += ["    <collision>", f'      <origin xyz="{fmt(cc)}" rpy="0 0 0"/>',
                  f'      <geometry><box size="{fmt(csize)}"/></geometry>', "    </collision>"]
        s.append("  </link>")
        self.parts.append("\n".join(s))
        self.masses[name] = mass

    def joint(self, name, parent, child, xyz, axis=None, lower=0.0, upper=0.0, effort=0.0,
              velocity=0.0, comment=None, rpy=(0.0, 0.0, 0.0)):
        kind = "fixed" if axis is None else "revolute"
        s = []
        if comment:
            s.append(f"  <!-- {comment} -->")
        s += [f'  <joint name="{name}" type="{kind}">',
              f'    <parent link="{parent}"/>', f'    <child link="{child}"/>',
              f'    <origin xyz="{fmt(xyz)}" rpy="{fmt(rpy, 12)}"/>']
        if axis is not None:
            s += [f'    <axis xyz="{fmt(axis)}"/>',
                  f'    <limit lower="{lower:.6g}" upper="{upper:.6g}" effort="{effort:.6g}" '
                  f'velocity="{velocity:.6g}"/>']
        s.append("  </joint>")
        self.parts.append("\n".join(s))

    def frame(self, name, parent, xyz, mass=FRAME_MASS, comment=None, rpy=(0.0, 0.0, 0.0), **link):
        """A frame link `name` on the fixed joint `<name>_joint` at `xyz`/`rpy` in `parent`."""
        self.joint(f"{name}_joint", parent, name, xyz, comment=comment, rpy=rpy)
        self.link(name, mass, **link)

    def comment(self, text):
        self.parts.append(f"  <!-- {text} -->")

    def text(self) -> str:
        head = [
            '<?xml version="1.0"?>',
            "<!-- GENERATED by robot_description/make_escher_urdf.py: edit the script, not this file. -->",
            f"<robot name={quoteattr(self.name)}>",
            '  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>',
            '  <material name="dark"><color rgba="0.25 0.25 0.3 1"/></material>',
            '  <material name="rubber"><color rgba="0.1 0.1 0.1 1"/></material>',
        ]
        return "\n".join(head + self.parts + ["</robot>", ""])


X, Y, Z = (1, 0, 0), (0, 1, 0), (0, 0, 1)


def leg(u: Urdf, s: str, sign: float) -> None:
    """6-DoF series-elastic leg: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll."""
    u.comment(f"{'left' if sign > 0 else 'right'} leg (series-elastic actuators)")
    u.joint(f"{s}_hip_yaw", "pelvis", f"{s}_hip_yaw_link", (0, sign * HIP_Y, -HIP_Z), Z,
            -0.6, 0.6, 100, 6.0)
    u.link(f"{s}_hip_yaw_link", 1.5, (0, 0, -0.025), (0.10, 0.10, 0.05))
    u.joint(f"{s}_hip_roll", f"{s}_hip_yaw_link", f"{s}_hip_roll_link", (0, 0, -HIP_ROLL_Z), X,
            -0.5, 0.5, 200, 6.0)
    u.link(f"{s}_hip_roll_link", 2.0, (0, 0, 0), (0.10, 0.10, 0.10))
    u.joint(f"{s}_hip_pitch", f"{s}_hip_roll_link", f"{s}_thigh", (0, 0, 0), Y,
            -1.8, 0.6, 290, 6.0)
    u.link(f"{s}_thigh", 6.0, (0, 0, -0.18), (0.12, 0.12, THIGH),
           visual=((0.10, 0.10, THIGH), (0, 0, -THIGH / 2)))
    u.joint(f"{s}_knee", f"{s}_thigh", f"{s}_shank", (0, 0, -THIGH), Y, -0.05, 2.3, 290, 7.0)
    u.link(f"{s}_shank", 3.5, (0, 0, -0.17), (0.10, 0.10, SHANK),
           visual=((0.08, 0.08, SHANK), (0, 0, -SHANK / 2)))
    u.joint(f"{s}_ankle_pitch", f"{s}_shank", f"{s}_ankle_pitch_link", (0, 0, -SHANK), Y,
            -0.9, 0.6, 150, 7.0)
    u.link(f"{s}_ankle_pitch_link", 0.5, (0, 0, 0), (0.06, 0.06, 0.06))
    u.joint(f"{s}_ankle_roll", f"{s}_ankle_pitch_link", f"{s}_ankle_roll_link", (0, 0, 0), X,
            -0.4, 0.4, 100, 7.0)
    u.link(f"{s}_ankle_roll_link", 1.0, (0, 0, -0.02), (0.08, 0.08, 0.04))
    u.frame(f"{s}_ankle_ft", f"{s}_ankle_roll_link", (0, 0, -ANKLE_FT_Z), SENSOR_LINK_MASS,
            comment="ankle force-torque sensor frame (ATI Mini-58 stand-in)", size=(0.01, 0.01, 0.01))
    u.joint(f"{s}_foot_joint", f"{s}_ankle_ft", f"{s}_foot", (0, 0, 0))
    sole_box = ((2 * SOLE_A, 2 * SOLE_B, SOLE_T), (SOLE_X, 0, -SOLE_Z + SOLE_T / 2))
    u.link(f"{s}_foot", FOOT_MASS, (SOLE_X, 0, -SOLE_Z + SOLE_T / 2), sole_box[0],
           visual=sole_box, collision=sole_box, color="rubber")
    u.frame(f"{s}_sole", f"{s}_foot", (SOLE_X, 0, -SOLE_Z),
            comment="sole centre on the bottom face, z up (contact normal)")


def arm(u: Urdf, s: str, sign: float) -> None:
    """7-DoF arm (HDT Adroit stand-in) + 3-DoF hand with the palm pad on the hand's -x face."""
    u.comment(f"{'left' if sign > 0 else 'right'} arm")
    roll_lo, roll_hi = (-0.3, 2.8) if sign > 0 else (-2.8, 0.3)  # > 0 abducts the left arm
    u.joint(f"{s}_shoulder_pitch", "chest", f"{s}_shoulder_pitch_link",
            (0, sign * SHOULDER_Y, SHOULDER_Z), Y, -3.0, 1.2, 60, 2.5)
    u.link(f"{s}_shoulder_pitch_link", 1.0, (0, sign * 0.03, 0), (0.08, 0.08, 0.08))
    u.joint(f"{s}_shoulder_roll", f"{s}_shoulder_pitch_link", f"{s}_shoulder_roll_link",
            (0, sign * SHOULDER_ROLL_Y, 0), X, roll_lo, roll_hi, 60, 2.5)
    u.link(f"{s}_shoulder_roll_link", 1.0, (0, 0, -0.02), (0.08, 0.08, 0.08))
    u.joint(f"{s}_shoulder_yaw", f"{s}_shoulder_roll_link", f"{s}_upper_arm",
            (0, 0, -UPPER_ARM_A), Z, -2.5, 2.5, 40, 3.0)
    u.link(f"{s}_upper_arm", 1.5, (0, 0, -0.12), (0.08, 0.08, UPPER_ARM_B),
           visual=((0.07, 0.07, UPPER_ARM_B), (0, 0, -UPPER_ARM_B / 2)))
    u.joint(f"{s}_elbow_pitch", f"{s}_upper_arm", f"{s}_elbow_link", (0, 0, -UPPER_ARM_B), Y,
            -2.4, 0.1, 40, 3.0)
    u.link(f"{s}_elbow_link", 1.0, (0, 0, -0.02), (0.07, 0.07, 0.06))
    u.joint(f"{s}_elbow_roll", f"{s}_elbow_link", f"{s}_forearm", (0, 0, -FOREARM_A), Z,
            -2.5, 2.5, 30, 3.0)
    u.link(f"{s}_forearm", 1.0, (0, 0, -0.10), (0.06, 0.06, FOREARM_B),
           visual=((0.06, 0.06, FOREARM_B), (0, 0, -FOREARM_B / 2)))
    u.joint(f"{s}_wrist_pitch", f"{s}_forearm", f"{s}_wrist_link", (0, 0, -FOREARM_B), Y,
            -1.5, 1.5, 20, 3.0)
    u.link(f"{s}_wrist_link", 0.3, (0, 0, 0), (0.05, 0.05, 0.05))
    u.joint(f"{s}_wrist_yaw", f"{s}_wrist_link", f"{s}_hand", (0, 0, 0), X, -1.5, 1.5, 20, 3.0)
    # The hand: a 0.05 (x) by 0.08 (y) by HAND (z, distal = -z) block; the palm pad covers its
    # -x face (the palm faces backwards when the arm hangs, down when the forearm is horizontal).
    # Palm frame: origin on the pad's contact face, z = +x_hand (from the face into the hand),
    # x = distal (-z_hand), y = y_hand: rpy (0, pi/2, 0).
    pad = ((PALM_T, 2 * PALM_B, 2 * PALM_A), (-PALM_X - PALM_T / 2, 0, -PALM_Z))
    u.link(f"{s}_hand", 0.5, (0, 0, -0.06), (0.05, 0.08, HAND),
           visual=((0.05, 0.08, HAND), (0, 0, -HAND / 2)), collision=pad)
    u.frame(f"{s}_palm", f"{s}_hand", (-PALM_X - PALM_T, 0, -PALM_Z), rpy=(0.0, math.pi / 2, 0.0),
            comment="palm pad contact face centre; z = contact normal, from the pad face into the hand",
            visual=((2 * PALM_A, 2 * PALM_B, PALM_T), (0, 0, PALM_T / 2)), color="rubber")
    u.comment(f"{'left' if sign > 0 else 'right'} hand: two under-actuated fingers and a thumb "
              "(no collision shapes)")
    for name, xyz, axis, lo, hi in (
            ("finger_1", (0.0, 0.025, -HAND), Y, 0.0, 1.6),
            ("finger_2", (0.0, -0.025, -HAND), Y, 0.0, 1.6),
            ("thumb", (0.0, 0.0, -0.03), X, -1.0, 1.0)):
        u.joint(f"{s}_{name}", f"{s}_hand", f"{s}_{name}_link", xyz, axis, lo, hi, 5.0, 2.0)
        u.link(f"{s}_{name}_link", 0.1, (0, 0, -0.03), (0.02, 0.02, 0.06),
               visual=((0.015, 0.015, 0.05), (0, 0, -0.025)), color="dark")


def build() -> Urdf:
    u = Urdf("escher")
    u.comment("floating base: pelvis. The pelvis mass is what makes the total exactly "
              f"{TOTAL_MASS} kg.")
    u.parts.append("PELVIS_PLACEHOLDER")
    u.frame("pelvis_imu", "pelvis", (-0.05, 0, 0.02), comment="IMU (KVH 1750 stand-in) in the pelvis")
    leg(u, "l", +1.0)
    leg(u, "r", -1.0)
    u.comment("torso / neck / head: the 6 DoF beyond legs, arms and hands are "
              + ", ".join(TORSO_NECK_HEAD))
    u.joint("torso_yaw", "pelvis", "torso_yaw_link", (0, 0, TORSO_Z), Z, -0.8, 0.8, 150, 2.0)
    u.link("torso_yaw_link", 1.0, (0, 0, 0.02), (0.10, 0.10, 0.05))
    u.joint("torso_pitch", "torso_yaw_link", "torso_pitch_link", (0, 0, TORSO_PITCH_Z), Y,
            -0.3, 0.8, 200, 2.0)
    u.link("torso_pitch_link", 1.0, (0, 0, 0), (0.10, 0.10, 0.05))
    u.joint("torso_roll", "torso_pitch_link", "chest", (0, 0, 0), X, -0.3, 0.3, 200, 2.0)
    u.link("chest", 17.0, (-0.02, 0, 0.20), (0.30, 0.40, 0.42),
           visual=((0.28, 0.40, 0.40), (-0.02, 0, 0.20)))
    # chest children in name order (l_, neck_, r_): PyBullet and Pinocchio then list the
    # joints in the same order.
    arm(u, "l", +1.0)
    u.joint("neck_yaw", "chest", "neck_link", (0, 0, NECK_Z), Z, -1.2, 1.2, 10, 3.0)
    u.link("neck_link", 0.5, (0, 0, 0.02), (0.05, 0.05, 0.05))
    u.joint("neck_pitch", "neck_link", "head", (0, 0, NECK_PITCH_Z), Y, -0.6, 0.8, 10, 3.0)
    u.link("head", 3.0, (0.02, 0, 0.07), (0.16, 0.20, 0.14),
           visual=((0.16, 0.20, 0.13), (0.02, 0, 0.065)), color="dark")
    u.joint("lidar_roll", "head", "lidar_link", (0, 0, LIDAR_Z), X, -math.pi, math.pi, 5, 6.0,
            comment="spinning lidar (Hokuyo stand-in), the top of the robot")
    u.link("lidar_link", 1.0, (0, 0, 0), (0.06, 0.08, 0.06),
           visual=((0.06, 0.08, 0.06), (0, 0, 0)), color="dark")
    arm(u, "r", -1.0)
    pelvis_mass = TOTAL_MASS - sum(u.masses.values())
    assert pelvis_mass > 5.0, pelvis_mass
    ixx, iyy, izz = box_inertia(pelvis_mass, 0.25, 0.32, 0.18)
    u.parts[u.parts.index("PELVIS_PLACEHOLDER")] = "\n".join([
        '  <link name="pelvis">',
        "    <inertial>",
        '      <origin xyz="0 0 0.03" rpy="0 0 0"/>',
        f'      <mass value="{pelvis_mass:.6g}"/>',
        f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>',
        "    </inertial>",
        "    <visual>",
        '      <origin xyz="0 0 0.03" rpy="0 0 0"/>',
        '      <geometry><box size="0.22 0.30 0.16"/></geometry>',
        '      <material name="grey"/>',
        "    </visual>",
        "  </link>"])
    u.masses["pelvis"] = pelvis_mass
    return u


def main() -> None:
    out = Path(__file__).resolve().parent / "escher.urdf"
    u = build()
    out.write_text(u.text())
    print(f"wrote {out}: total mass {sum(u.masses.values()):.4f} kg")


if __name__ == "__main__":
    main()
