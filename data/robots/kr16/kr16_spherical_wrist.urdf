<?xml version="1.0"?>
<!-- robopack's third arm (issue 27): a 6-axis industrial arm with a spherical wrist, written from
     the published dimensions of the KUKA KR 16 (KUKA data sheet "KR 16": base to axis 2 675 mm,
     axis 1 to axis 2 offset 260 mm, axis 2 to axis 3 680 mm, axis 3 to the wrist 670 mm with a
     35 mm offset, wrist to flange 158 mm; reach 1,611 mm, payload 16 kg). Not KUKA's model: the
     joint frames are robopack's (z up; at q = 0 the upper arm stands vertical and the forearm
     points along +x), the limits are the data sheet's ranges shifted to these zeros, and the
     collision geometry is primitives around the links (with a 20 mm allowance). Its structure
     is neither S-R-S (7 joints) nor UR (axes 2, 3 and 4 are not parallel): the general
     numerical IK solves it. Lengths in m, angles in rad. -->
<robot name="kr16_spherical_wrist">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.1"/><mass value="90"/><inertia ixx="3" ixy="0" ixz="0" iyy="3" iyz="0" izz="3"/></inertial>
    <collision name="base"><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.22" length="0.2"/></geometry></collision>
  </link>
  <link name="link_1">
    <inertial><origin xyz="0.1 0 0.2"/><mass value="60"/><inertia ixx="2" ixy="0" ixz="0" iyy="2" iyz="0" izz="2"/></inertial>
    <collision name="column"><origin xyz="0.08 0 0.19"/><geometry><box size="0.45 0.36 0.38"/></geometry></collision>
  </link>
  <link name="link_2">
    <inertial><origin xyz="0 0 0.34"/><mass value="40"/><inertia ixx="2" ixy="0" ixz="0" iyy="2" iyz="0" izz="0.3"/></inertial>
    <collision name="upper_arm"><origin xyz="0 -0.12 0.34"/><geometry><box size="0.20 0.14 0.86"/></geometry></collision>
  </link>
  <link name="link_3">
    <inertial><origin xyz="0.2 0 0.03"/><mass value="25"/><inertia ixx="0.3" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision name="elbow"><origin xyz="0.05 0 0.03"/><geometry><box size="0.30 0.22 0.24"/></geometry></collision>
  </link>
  <link name="link_4">
    <inertial><origin xyz="0.3 0 0"/><mass value="12"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.4" iyz="0" izz="0.4"/></inertial>
    <collision name="forearm"><origin xyz="0.28 0 0" rpy="0 1.5707963268 0"/><geometry><cylinder radius="0.075" length="0.48"/></geometry></collision>
  </link>
  <link name="link_5">
    <inertial><origin xyz="0.03 0 0"/><mass value="4"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision name="wrist"><origin xyz="0 0 0" rpy="1.5707963268 0 0"/><geometry><cylinder radius="0.065" length="0.16"/></geometry></collision>
  </link>
  <link name="link_6">
    <inertial><origin xyz="0.05 0 0"/><mass value="1"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
    <collision name="flange"><origin xyz="0.045 0 0" rpy="0 1.5707963268 0"/><geometry><cylinder radius="0.045" length="0.05"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_a1" type="revolute">
    <parent link="base_link"/><child link="link_1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3.2288591" upper="3.2288591" velocity="2.72" effort="2000"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <parent link="link_1"/><child link="link_2"/><origin xyz="0.26 0 0.475"/><axis xyz="0 1 0"/>
    <limit lower="-1.134464" upper="2.094395" velocity="2.72" effort="2000"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <parent link="link_2"/><child link="link_3"/><origin xyz="0 0 0.68"/><axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.268928" velocity="2.72" effort="1000"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <parent link="link_3"/><child link="link_4"/><origin xyz="0.10 0 0.035"/><axis xyz="1 0 0"/>
    <limit lower="-6.1086524" upper="6.1086524" velocity="5.93" effort="300"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <parent link="link_4"/><child link="link_5"/><origin xyz="0.57 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.268928" upper="2.268928" velocity="5.93" effort="300"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <parent link="link_5"/><child link="link_6"/><origin xyz="0.08 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-6.1086524" upper="6.1086524" velocity="12.3" effort="100"/>
  </joint>
  <joint name="joint_tool0" type="fixed">
    <parent link="link_6"/><child link="tool0"/><origin xyz="0.078 0 0" rpy="0 1.5707963268 0"/>
  </joint>
</robot>
