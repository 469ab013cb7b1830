<?xml version="1.0"?>
<!-- big13: differential base + prismatic torso lift + 7-DoF arm (Franka Panda kinematics, joint
     origins rotated by rpy = +-pi/2 as in the vendor URDF) + pan-tilt head: 13 coordinates.
     Masses and inertias are plausible round values with off-diagonal terms, not vendor data.
     The wheel radius comes from the wheels' collision cylinders. The visual, material,
     transmission and gazebo elements are there because real URDFs have them; the generator
     ignores them. So are the quirks of shipped vendor files, which the loader repairs with a
     warning each: rpy rounded to "1.5708", two 1e-6 kg sensor links whose inertia is not
     positive semidefinite, wheels axisymmetric only to ~1e-5 (products of inertia of 2e-8 to
     4e-8 kg m^2), passive caster joints and a gripper with a mimic finger (locked in robot.yaml). -->
<robot name="big13">
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>

  <!-- Mobile base -->
  <link name="base_link">
    <inertial>
      <origin xyz="-0.04 0.002 0.16" rpy="0 0 0"/>
      <mass value="38.0"/>
      <inertia ixx="1.21" ixy="0.011" ixz="-0.052" iyy="1.43" iyz="0.004" izz="1.95"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://big13/meshes/base.stl"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <link name="wheel_right_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.0043" ixy="3e-8" ixz="4e-8" iyy="0.0078" iyz="-2e-8" izz="0.0043"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.0985" length="0.04"/></geometry>
    </collision>
  </link>
  <link name="wheel_left_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.0043" ixy="3e-8" ixz="4e-8" iyy="0.0078" iyz="-2e-8" izz="0.0043"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.0985" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.2022 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.2022 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="caster_front_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="caster_front_joint" type="continuous">
    <parent link="base_link"/>
    <child link="caster_front_link"/>
    <origin xyz="0.17 0 -0.065" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_back_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="caster_back_joint" type="continuous">
    <parent link="base_link"/>
    <child link="caster_back_link"/>
    <origin xyz="-0.17 0 -0.065" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="laser_link">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.17"/>
      <inertia ixx="0.00007" ixy="0" ixz="0" iyy="0.00007" iyz="0" izz="0.00009"/>
    </inertial>
  </link>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser_link"/>
    <origin xyz="0.2 0 0.1" rpy="0 0 0"/>
  </joint>

  <!-- An IMU as CAD exports it: 1e-6 kg, inertia not positive semidefinite (eigenvalues
       -3.5e-8, 3.5e-8, 9.1e-8 kg m^2); the loader projects it with a warning. -->
  <link name="imu_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-6"/>
      <inertia ixx="2.8e-8" ixy="6.3e-8" ixz="0" iyy="2.8e-8" iyz="0" izz="3.5e-8"/>
    </inertial>
  </link>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="-0.02 0 0.21" rpy="0 0 0"/>
  </joint>

  <!-- Torso lift -->
  <link name="torso_link">
    <inertial>
      <origin xyz="-0.01 0.001 0.28" rpy="0 0 0"/>
      <mass value="9.5"/>
      <inertia ixx="0.29" ixy="0.0011" ixz="0.0042" iyy="0.27" iyz="-0.0007" izz="0.052"/>
    </inertial>
  </link>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="torso_link"/>
    <origin xyz="-0.062 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.35" effort="1500" velocity="0.07"/>
  </joint>
  <transmission name="torso_lift_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="torso_lift_joint"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="torso_lift_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>

  <!-- Arm: Panda kinematics on a mount at the front of the torso -->
  <link name="arm_link0">
    <inertial>
      <origin xyz="-0.025 0 0.05" rpy="0 0 0"/>
      <mass value="0.63"/>
      <inertia ixx="0.0013" ixy="0" ixz="0.0001" iyy="0.0015" iyz="0" izz="0.0017"/>
    </inertial>
  </link>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="torso_link"/>
    <child link="arm_link0"/>
    <origin xyz="0.15 0 0.42" rpy="0 0 0"/>
  </joint>
  <link name="arm_link1">
    <inertial>
      <origin xyz="0.0039 0.0021 -0.0475" rpy="0 0 0"/>
      <mass value="4.97"/>
      <inertia ixx="0.7034" ixy="-0.000139" ixz="0.0067" iyy="0.7066" iyz="0.0192" izz="0.0091"/>
    </inertial>
  </link>
  <joint name="arm_joint1" type="revolute">
    <parent link="arm_link0"/>
    <child link="arm_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="arm_link2">
    <inertial>
      <origin xyz="-0.0031 -0.0287 0.0027" rpy="0 0 0"/>
      <mass value="0.646"/>
      <inertia ixx="0.0079" ixy="-0.0031" ixz="0.0001" iyy="0.0281" iyz="0.0007" izz="0.0259"/>
    </inertial>
  </link>
  <joint name="arm_joint2" type="revolute">
    <parent link="arm_link1"/>
    <child link="arm_link2"/>
    <origin xyz="0 0 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="arm_link3">
    <inertial>
      <origin xyz="0.0275 0.0393 -0.0666" rpy="0 0 0"/>
      <mass value="3.228"/>
      <inertia ixx="0.0372" ixy="-0.0048" ixz="-0.0114" iyy="0.0361" iyz="-0.0128" izz="0.0108"/>
    </inertial>
  </link>
  <joint name="arm_joint3" type="revolute">
    <parent link="arm_link2"/>
    <child link="arm_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="arm_link4">
    <inertial>
      <origin xyz="-0.0532 0.1045 0.0274" rpy="0 0 0"/>
      <mass value="3.587"/>
      <inertia ixx="0.0259" ixy="0.0078" ixz="-0.0013" iyy="0.0196" iyz="0.0086" izz="0.0283"/>
    </inertial>
  </link>
  <joint name="arm_joint4" type="revolute">
    <parent link="arm_link3"/>
    <child link="arm_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="arm_link5">
    <inertial>
      <origin xyz="-0.0119 0.0416 -0.1022" rpy="0 0 0"/>
      <mass value="1.225"/>
      <inertia ixx="0.0355" ixy="-0.0021" ixz="-0.004" iyy="0.0294" iyz="0.0023" izz="0.0087"/>
    </inertial>
  </link>
  <joint name="arm_joint5" type="revolute">
    <parent link="arm_link4"/>
    <child link="arm_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="arm_link6">
    <inertial>
      <origin xyz="0.06 -0.0141 -0.0104" rpy="0 0 0"/>
      <mass value="1.666"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="-0.0012" iyy="0.004" iyz="-0.0003" izz="0.0049"/>
    </inertial>
  </link>
  <joint name="arm_joint6" type="revolute">
    <parent link="arm_link5"/>
    <child link="arm_link6"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <link name="arm_link7">
    <inertial>
      <origin xyz="0.0105 -0.0043 0.0614" rpy="0 0 0"/>
      <mass value="0.735"/>
      <inertia ixx="0.0125" ixy="-0.0004" ixz="-0.0011" iyy="0.01" iyz="-0.0007" izz="0.0048"/>
    </inertial>
  </link>
  <joint name="arm_joint7" type="revolute">
    <parent link="arm_link6"/>
    <child link="arm_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="arm_hand">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.0025" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0023"/>
    </inertial>
  </link>
  <joint name="arm_hand_joint" type="fixed">
    <parent link="arm_link7"/>
    <child link="arm_hand"/>
    <origin xyz="0 0 0.107" rpy="0 0 -0.7853981633974483"/>
  </joint>

  <!-- Pan-tilt head on top of the torso -->
  <link name="head_pan_link">
    <inertial>
      <origin xyz="0.01 0 0.04" rpy="0 0 0"/>
      <mass value="0.62"/>
      <inertia ixx="0.0012" ixy="0.00002" ixz="0.0001" iyy="0.0011" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="head_pan_joint" type="revolute">
    <parent link="torso_link"/>
    <child link="head_pan_link"/>
    <origin xyz="0.02 0 0.58" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.24" upper="1.24" effort="5" velocity="3"/>
  </joint>
  <link name="head_tilt_link">
    <inertial>
      <origin xyz="0.04 0 0.02" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.0021" ixy="0.0001" ixz="-0.0002" iyy="0.0018" iyz="0.00005" izz="0.0024"/>
    </inertial>
  </link>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <origin xyz="0.08 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.98" upper="0.79" effort="5" velocity="3"/>
  </joint>
  <link name="head_camera_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.00005" iyz="0" izz="0.00005"/>
    </inertial>
  </link>
  <joint name="head_camera_joint" type="fixed">
    <parent link="head_tilt_link"/>
    <child link="head_camera_link"/>
    <origin xyz="0.05 0 0.03" rpy="-1.5708 0 -1.5708"/>
  </joint>
  <gazebo reference="base_link"><material>Gazebo/Grey</material></gazebo>
  <!-- Gripper fingers: the second mimics the first; both are locked from robot.yaml, so they
       add no coordinate. Their 1e-6 kg keeps the hand's lumped numbers. -->
  <link name="arm_leftfinger">
    <inertial>
      <origin xyz="0 0.01 0.02" rpy="0 0 0"/>
      <mass value="1e-6"/>
      <inertia ixx="2e-10" ixy="0" ixz="0" iyy="2e-10" iyz="0" izz="1e-10"/>
    </inertial>
    <visual><geometry><mesh filename="package://big13/meshes/finger.dae"/></geometry></visual>
  </link>
  <link name="arm_rightfinger">
    <inertial>
      <origin xyz="0 -0.01 0.02" rpy="0 0 0"/>
      <mass value="1e-6"/>
      <inertia ixx="2e-10" ixy="0" ixz="0" iyy="2e-10" iyz="0" izz="1e-10"/>
    </inertial>
    <visual><geometry><mesh filename="package://big13/meshes/finger.dae"/></geometry></visual>
  </link>
  <joint name="arm_finger_joint1" type="prismatic">
    <parent link="arm_hand"/>
    <child link="arm_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <joint name="arm_finger_joint2" type="prismatic">
    <parent link="arm_hand"/>
    <child link="arm_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="arm_finger_joint1" multiplier="1" offset="0"/>
  </joint>
  <link name="head_camera_depth_frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-6"/>
      <inertia ixx="2.8e-8" ixy="6.3e-8" ixz="0" iyy="2.8e-8" iyz="0" izz="3.5e-8"/>
    </inertial>
  </link>
  <joint name="head_camera_depth_joint" type="fixed">
    <parent link="head_tilt_link"/>
    <child link="head_camera_depth_frame"/>
    <origin xyz="0.05 0.02 0.03" rpy="0 0 0"/>
  </joint>
</robot>
