<?xml version="1.0"?>
<!-- robopack suction end effector, attached at the iiwa flange (frame tool_flange = the arm's
     flange frame), after the paper's gripper (section 5.1): "a suction cup to grasp an object, a
     joint motor to control the direction of the cup". A motorised joint about the tool axis (the
     flange z axis, cup_joint, held at 0) carries a slender tube; at the tube's lower end the
     cup-direction joint (cup_pitch_joint, about the tube frame's x axis) points the cup along the
     tube (0: top grasps) or sideways (pi/2: the cup axis along the tube frame's -y, for side
     grasps with the tube vertical). A camera body is fixed to the housing. The tool centre point
     "tcp" is the centre of the cup's lip, its z axis the cup axis pointing out of the tool.
     Lengths in m. The cup's passive linear compliance is not modelled (rigid). The tube is long
     enough (flange to cup lip 0.39 m at pitch 0) that the housing stays above the paper's 360 mm
     deep box's rim when placing a 35 mm item on its floor. -->
<robot name="suction_tool">
  <link name="tool_flange">
    <inertial><origin xyz="0 0 0.03"/><mass value="0.6"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0006"/></inertial>
    <!-- motor housing -->
    <collision name="housing"><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.045" length="0.06"/></geometry></collision>
    <!-- RGB-D camera body, beside the housing -->
    <collision name="camera"><origin xyz="0.075 0 0.03"/><geometry><box size="0.05 0.10 0.035"/></geometry></collision>
  </link>
  <link name="tube_link">
    <inertial><origin xyz="0 0 0.10875"/><mass value="0.2"/><inertia ixx="0.0015" ixy="0" ixz="0" iyy="0.0015" iyz="0" izz="0.00001"/></inertial>
    <!-- tube (its inertial origin keeps the tube and cup's centre of mass at 0.15 m) -->
    <collision name="tube"><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.010" length="0.30"/></geometry></collision>
  </link>
  <link name="cup_link">
    <inertial><origin xyz="0 0 0.015"/><mass value="0.05"/><inertia ixx="0.000006" ixy="0" ixz="0" iyy="0.000006" iyz="0" izz="0.000004"/></inertial>
    <!-- suction cup: 40 mm lip (the cup size every consumer reads: motion::tool_cup_diameter) -->
    <collision name="cup"><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.020" length="0.03"/></geometry></collision>
  </link>
  <link name="tcp"/>
  <joint name="cup_joint" type="revolute">
    <parent link="tool_flange"/><child link="tube_link"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.141593" upper="3.141593" velocity="3.141593" effort="2"/>
  </joint>
  <joint name="cup_pitch_joint" type="revolute">
    <parent link="tube_link"/><child link="cup_link"/>
    <origin xyz="0 0 0.30" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1.570796327" velocity="3.141593" effort="2"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="cup_link"/><child link="tcp"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
</robot>
