<?xml version="1.0"?>
<!-- robopack suction end effector, attached at the iiwa flange (frame tool_flange = the arm's
     flange frame). A motorised joint about the cup axis (the flange z axis) carries a slender tube
     and the suction cup; a camera body is fixed to the housing. The tool centre point "tcp" is the
     centre of the cup's lip, its z axis the cup axis pointing out of the tool. Lengths in m.
     The cup's passive linear compliance is not modelled (rigid). The tube is long enough
     (flange to cup lip 0.39 m) that the housing stays above the paper's 360 mm deep box's rim
     when placing a 35 mm item on its floor. -->
<robot name="suction_tool">
  <link name="tool_flange">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.6"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0006"/></inertial>
    <!-- motor housing -->
    <collision name="housing"><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.045" length="0.06"/></geometry></collision>
    <!-- RGB-D camera body, beside the housing -->
    <collision name="camera"><origin xyz="0.075 0 0.03"/><geometry><box size="0.05 0.10 0.035"/></geometry></collision>
  </link>
  <link name="cup_link">
    <inertial><origin xyz="0 0 0.15"/><mass value="0.25"/><inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.00003"/></inertial>
    <!-- tube -->
    <collision name="tube"><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.010" length="0.30"/></geometry></collision>
    <!-- suction cup -->
    <collision name="cup"><origin xyz="0 0 0.315"/><geometry><cylinder radius="0.012" length="0.03"/></geometry></collision>
  </link>
  <link name="tcp"/>
  <joint name="cup_joint" type="revolute">
    <parent link="tool_flange"/><child link="cup_link"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141593" upper="3.141593" velocity="3.141593" effort="2"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="cup_link"/><child link="tcp"/>
    <origin xyz="0 0 0.33" rpy="0 0 0"/>
  </joint>
</robot>
