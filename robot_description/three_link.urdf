<?xml version="1.0"?>
<!-- The planar three-link arm of thesis Section 5.3 (Figure 5.3).
     Three links of 0.432 m, each 17.4 kg ("each link is 0.432 m long, and at an evenly-distributed
     17.4 kg": read per link, the mass spread uniformly along the link: a solid rod of radius 0.04 m,
     CoM at mid-length, I = m L^2/12 + m r^2/4 about the transverse axes, m r^2/2 about the rod).
     Base `base`, held to the world in the simulation by a fixed constraint whose force is the base
     force-torque sensor reading (escher_core/three_link/world.py says why not PyBullet's joint
     sensor) -> fixed joint `base_ft` (the sensor frame, world-aligned at the origin) -> `ft_plate` (the sensor's
     0.5 kg top plate) -> joint_1, joint_2, joint_3 (revolute about y: the arm moves in the x-z plane,
     gravity -z in that plane) -> link_3 ends in a 0.02 m sphere, the end effector `tip` (a 1 g frame link), the
     only collision shape. Link frames sit at their joints; each link points along its local +x. -->
<robot name="three_link">
  <link name="base">
    <inertial>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="base_ft" type="fixed">
    <parent link="base"/>
    <child link="ft_plate"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ft_plate">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0006"/>
    </inertial>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="ft_plate"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2000" velocity="10"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="link_1">
    <inertial>
      <origin xyz="0.216 0 0" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.01392" ixy="0" ixz="0" iyy="0.2775648" iyz="0" izz="0.2775648"/>
    </inertial>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.432 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2000" velocity="10"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="link_2">
    <inertial>
      <origin xyz="0.216 0 0" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.01392" ixy="0" ixz="0" iyy="0.2775648" iyz="0" izz="0.2775648"/>
    </inertial>
  </link>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.432 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2000" velocity="10"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="link_3">
    <inertial>
      <origin xyz="0.216 0 0" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.01392" ixy="0" ixz="0" iyy="0.2775648" iyz="0" izz="0.2775648"/>
    </inertial>
    <collision>
      <origin xyz="0.432 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <joint name="tip" type="fixed">
    <parent link="link_3"/>
    <child link="tip"/>
    <origin xyz="0.432 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/>
    </inertial>
  </link>
</robot>
