<?xml version="1.0"?>
<!-- KUKA LBR iiwa 14 R820, written from its published kinematic data (frame offsets along z,
     joint axes, position/velocity/torque limits, link masses). Zero configuration: arm straight up.
     Collision geometry: one cylinder per link along its segment plus a sphere at the next joint
     (together a capsule-like hull); inertias are solid-cylinder approximations. -->
<robot name="iiwa14">
  <link name="iiwa_link_0">
    <inertial><origin xyz="0 0 0.07875"/><mass value="5"/><inertia ixx="0.02046" ixy="0" ixz="0" iyy="0.02046" iyz="0" izz="0.02025"/></inertial>
    <collision name="iiwa_link_0_body"><origin xyz="0 0 0.05375"/><geometry><cylinder radius="0.09" length="0.10750"/></geometry></collision>
    <collision name="iiwa_link_0_joint"><origin xyz="0 0 0.15750"/><geometry><sphere radius="0.0700"/></geometry></collision>
  </link>
  <link name="iiwa_link_1">
    <inertial><origin xyz="0 0 0.10125"/><mass value="5.76"/><inertia ixx="0.02674" ixy="0" ixz="0" iyy="0.02674" iyz="0" izz="0.01411"/></inertial>
    <collision name="iiwa_link_1_body"><origin xyz="0 0 0.08625"/><geometry><cylinder radius="0.07" length="0.17250"/></geometry></collision>
    <collision name="iiwa_link_1_joint"><origin xyz="0 0 0.20250"/><geometry><sphere radius="0.0700"/></geometry></collision>
  </link>
  <link name="iiwa_link_2">
    <inertial><origin xyz="0 0 0.10225"/><mass value="6.35"/><inertia ixx="0.02991" ixy="0" ixz="0" iyy="0.02991" iyz="0" izz="0.01556"/></inertial>
    <collision name="iiwa_link_2_body"><origin xyz="0 0 0.10225"/><geometry><cylinder radius="0.07" length="0.14450"/></geometry></collision>
    <collision name="iiwa_link_2_joint"><origin xyz="0 0 0.20450"/><geometry><sphere radius="0.0650"/></geometry></collision>
  </link>
  <link name="iiwa_link_3">
    <inertial><origin xyz="0 0 0.10775"/><mass value="3.5"/><inertia ixx="0.01724" ixy="0" ixz="0" iyy="0.01724" iyz="0" izz="0.00739"/></inertial>
    <collision name="iiwa_link_3_body"><origin xyz="0 0 0.09275"/><geometry><cylinder radius="0.065" length="0.18550"/></geometry></collision>
    <collision name="iiwa_link_3_joint"><origin xyz="0 0 0.21550"/><geometry><sphere radius="0.0650"/></geometry></collision>
  </link>
  <link name="iiwa_link_4">
    <inertial><origin xyz="0 0 0.09225"/><mass value="3.5"/><inertia ixx="0.01363" ixy="0" ixz="0" iyy="0.01363" iyz="0" izz="0.00739"/></inertial>
    <collision name="iiwa_link_4_body"><origin xyz="0 0 0.09225"/><geometry><cylinder radius="0.065" length="0.12450"/></geometry></collision>
    <collision name="iiwa_link_4_joint"><origin xyz="0 0 0.18450"/><geometry><sphere radius="0.0600"/></geometry></collision>
  </link>
  <link name="iiwa_link_5">
    <inertial><origin xyz="0 0 0.10775"/><mass value="3.5"/><inertia ixx="0.01670" ixy="0" ixz="0" iyy="0.01670" iyz="0" izz="0.00630"/></inertial>
    <collision name="iiwa_link_5_body"><origin xyz="0 0 0.09275"/><geometry><cylinder radius="0.06" length="0.18550"/></geometry></collision>
    <collision name="iiwa_link_5_joint"><origin xyz="0 0 0.21550"/><geometry><sphere radius="0.0550"/></geometry></collision>
  </link>
  <link name="iiwa_link_6">
    <inertial><origin xyz="0 0 0.04050"/><mass value="1.8"/><inertia ixx="0.00235" ixy="0" ixz="0" iyy="0.00235" iyz="0" izz="0.00272"/></inertial>
    <collision name="iiwa_link_6_body"><origin xyz="0 0 0.04050"/><geometry><cylinder radius="0.055" length="0.02100"/></geometry></collision>
    <collision name="iiwa_link_6_joint"><origin xyz="0 0 0.08100"/><geometry><sphere radius="0.0450"/></geometry></collision>
  </link>
  <link name="iiwa_link_7">
    <inertial><origin xyz="0 0 0.02250"/><mass value="1.2"/><inertia ixx="0.00081" ixy="0" ixz="0" iyy="0.00081" iyz="0" izz="0.00121"/></inertial>
    <collision name="iiwa_link_7_body"><origin xyz="0 0 0.02250"/><geometry><cylinder radius="0.045" length="0.04500"/></geometry></collision>
  </link>
  <link name="iiwa_link_ee"/>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/><child link="iiwa_link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="1.483530" effort="320"/>
  </joint>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/><child link="iiwa_link_2"/>
    <origin xyz="0 0 0.2025" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.483530" effort="320"/>
  </joint>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/><child link="iiwa_link_3"/>
    <origin xyz="0 0 0.2045" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="1.745329" effort="176"/>
  </joint>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/><child link="iiwa_link_4"/>
    <origin xyz="0 0 0.2155" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="1.308997" effort="176"/>
  </joint>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/><child link="iiwa_link_5"/>
    <origin xyz="0 0 0.1845" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" velocity="2.268928" effort="110"/>
  </joint>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/><child link="iiwa_link_6"/>
    <origin xyz="0 0 0.2155" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" velocity="2.356194" effort="40"/>
  </joint>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/><child link="iiwa_link_7"/>
    <origin xyz="0 0 0.081" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.054326" upper="3.054326" velocity="2.356194" effort="40"/>
  </joint>
  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/><child link="iiwa_link_ee"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
</robot>
