<?xml version="1.0"?>
<!-- Offset-axle base with a lift (see robot.yaml). -->
<robot name="offset_base">
  <link name="base_link">
    <inertial>
      <origin xyz="0.1 -0.03 0.12" rpy="0 0 0"/>
      <mass value="18"/>
      <inertia ixx="0.42" ixy="0.015" ixz="-0.02" iyy="0.61" iyz="0.01" izz="0.83"/>
    </inertial>
  </link>
  <link name="right_wheel">
    <inertial>
      <mass value="0.9"/>
      <inertia ixx="0.0016" ixy="0" ixz="0" iyy="0.0029" iyz="0" izz="0.0016"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="left_wheel">
    <inertial>
      <mass value="0.9"/>
      <inertia ixx="0.0016" ixy="0" ixz="0" iyy="0.0029" iyz="0" izz="0.0016"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="-0.2 -0.15 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="-0.2 0.25 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0.02 0 0.05" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.012" ixy="0.001" ixz="0" iyy="0.014" iyz="-0.0005" izz="0.009"/>
    </inertial>
  </link>
  <joint name="lift" type="prismatic">
    <parent link="base_link"/>
    <child link="carriage"/>
    <origin xyz="0.15 0.02 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.5" effort="200" velocity="0.3"/>
  </joint>
</robot>
