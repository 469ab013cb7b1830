<?xml version="1.0"?>
<!-- Vendor-style quirk: rounded rpy. Written for the vendor-quirk tests: plausible round numbers, not vendor data. -->
<robot name="quirk_rounded_rpy">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.05 0 0.12" rpy="0 0 0"/>
      <mass value="12"/>
      <inertia ixx="0.35" ixy="0.004" ixz="-0.01" iyy="0.42" iyz="0.002" izz="0.55"/>
    </inertial>
  </link>
  <link name="wheel_r">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0025"/>
    </inertial>
  </link>
  <link name="wheel_l">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0025"/>
    </inertial>
  </link>
  <joint name="wheel_r_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_r"/>
    <origin xyz="-0.1 -0.2 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="wheel_l_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_l"/>
    <origin xyz="-0.1 0.2 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 1.5708 0"/>
      <mass value="2"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.2 0 0.01" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0.0002" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.3" rpy="1.5708 0 3.1416"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="1.5708 0 3.1416"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
</robot>
