<?xml version="1.0"?>
<!-- The paper's mobile manipulator (see robot.yaml for the choices and inconsistencies). -->
<robot name="paper">
  <!-- Platform: m_p = 10 kg, I_p = 5 kg m^2 about z, mass centre on the axle (0.001 m behind
       the reference point, which is this link's origin, at axle height). -->
  <link name="base_link">
    <inertial>
      <origin xyz="-0.001 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="2.6" ixy="0" ixz="0" iyy="2.6" iyz="0" izz="5"/>
    </inertial>
  </link>

  <!-- Wheels: r = 0.05 m, track 2l = 0.35 m, spin inertia I_w = 1 kg m^2 about y. -->
  <link name="wheel_r">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="1" iyz="0" izz="0.5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry>
    </collision>
  </link>
  <link name="wheel_l">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="1" iyz="0" izz="0.5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="wheel_r_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_r"/>
    <origin xyz="-0.001 -0.175 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="wheel_l_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_l"/>
    <origin xyz="-0.001 0.175 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <!-- Link 1: m1 = 1 kg, I1 = 1 kg m^2 about its vertical joint axis, l1 = 0.051 m. -->
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.0255" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.6" ixy="0" ixz="0" iyy="0.6" iyz="0" izz="1"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="5"/>
  </joint>

  <!-- Link 2: m2 = 1 kg, I2 = 1 kg m^2 about the horizontal joint axis, centre of mass
       l2 = 0.051 m below the joint at theta2 = 0. -->
  <link name="link2">
    <inertial>
      <origin xyz="0 0 -0.051" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.6" ixy="0" ixz="0" iyy="1" iyz="0" izz="0.6"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.051" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="5"/>
  </joint>
</robot>
