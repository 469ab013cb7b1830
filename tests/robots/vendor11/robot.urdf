<?xml version="1.0"?>
<!-- vendor11: a telescoping-arm mobile manipulator in the style of a vendor package (lift, four
     telescoping arm segments, wrist yaw-pitch-roll: 11 coordinates, five of them prismatic), with
     the quirks such packages carry: rounded rpy, 1e-6 kg sensor links with non-PSD inertia, wheels
     axisymmetric to ~1e-4, a passive caster, a pan-tilt head and a mimic finger, meshes that are
     not shipped. Plausible numbers, not vendor data. -->
<robot name="vendor11">
  <link name="base_footprint">
  </link>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.109 -0.0024 0.07" rpy="0 0 0"/>
      <mass value="18.6"/>
      <inertia ixx="0.131" ixy="0.0019" ixz="-0.0119" iyy="0.186" iyz="0.0002" izz="0.245"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor11_description/meshes/base_link.STL"/></geometry>
    </visual>
  </link>
  <link name="link_right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.00035" ixy="4e-08" ixz="3e-08" iyy="0.00035" iyz="-2e-08" izz="0.00065"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor11_description/meshes/right_wheel.STL"/></geometry>
    </visual>
    <collision>
      <geometry><cylinder radius="0.0508" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="joint_right_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="link_right_wheel"/>
    <origin xyz="0 -0.1698 0.0008" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link_left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="0.00035" ixy="4e-08" ixz="3e-08" iyy="0.00035" iyz="-2e-08" izz="0.00065"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor11_description/meshes/left_wheel.STL"/></geometry>
    </visual>
    <collision>
      <geometry><cylinder radius="0.0508" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="joint_left_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="link_left_wheel"/>
    <origin xyz="0 0.1698 0.0008" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <joint name="caster_joint" type="continuous">
    <parent link="base_link"/>
    <child link="caster_link"/>
    <origin xyz="-0.245 0 -0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="imu_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-06"/>
      <inertia ixx="2.8e-08" ixy="6.3e-08" ixz="0" iyy="2.8e-08" iyz="0" izz="3.5e-08"/>
    </inertial>
  </link>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="-0.12 0 0.12" rpy="0 0 0"/>
  </joint>
  <link name="link_mast">
    <inertial>
      <origin xyz="0.0066 0.67 0.0011" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.23" ixy="0.001" ixz="0.0001" iyy="0.0034" iyz="0.0002" izz="0.23"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor11_description/meshes/mast.STL"/></geometry>
    </visual>
  </link>
  <joint name="joint_mast" type="fixed">
    <parent link="base_link"/>
    <child link="link_mast"/>
    <origin xyz="-0.067 0.135 0.0284" rpy="1.5708 0 -1.5708"/>
  </joint>
  <link name="link_lift">
    <inertial>
      <origin xyz="-0.0547 0.0382 0.0013" rpy="0 0 0"/>
      <mass value="1.09"/>
      <inertia ixx="0.0034" ixy="0.0004" ixz="0.0001" iyy="0.0028" iyz="-0.0001" izz="0.0041"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor11_description/meshes/lift.STL"/></geometry>
    </visual>
  </link>
  <joint name="joint_lift" type="prismatic">
    <parent link="link_mast"/>
    <child link="link_lift"/>
    <origin xyz="-0.037 0.1 0.0284" rpy="-1.5708 1.5708 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.1" effort="50" velocity="2"/>
  </joint>
  <link name="link_arm_l4">
    <inertial>
      <origin xyz="-1.6e-6 -0.0004 -0.097" rpy="0 0 0"/>
      <mass value="0.068"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <joint name="joint_arm_l4" type="fixed">
    <parent link="link_lift"/>
    <child link="link_arm_l4"/>
    <origin xyz="-0.25 0 0" rpy="1.5708 0 -1.5708"/>
  </joint>
  <link name="link_arm_l3">
    <inertial>
      <origin xyz="0 0.001 -0.15" rpy="0 0 0"/>
      <mass value="0.096"/>
      <inertia ixx="0.0015999999999999999" ixy="1e-06" ixz="0" iyy="0.0015999999999999999" iyz="0" izz="2e-05"/>
    </inertial>
  </link>
  <joint name="joint_arm_l3" type="prismatic">
    <parent link="link_arm_l4"/>
    <child link="link_arm_l3"/>
    <origin xyz="0 0 0.013" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.13" effort="50" velocity="2"/>
  </joint>
  <link name="link_arm_l2">
    <inertial>
      <origin xyz="0 0.001 -0.13999999999999999" rpy="0 0 0"/>
      <mass value="0.11"/>
      <inertia ixx="0.0015" ixy="1e-06" ixz="0" iyy="0.0015" iyz="0" izz="2e-05"/>
    </inertial>
  </link>
  <joint name="joint_arm_l2" type="prismatic">
    <parent link="link_arm_l3"/>
    <child link="link_arm_l2"/>
    <origin xyz="0 0 0.013" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.13" effort="50" velocity="2"/>
  </joint>
  <link name="link_arm_l1">
    <inertial>
      <origin xyz="0 0.001 -0.13" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.0014" ixy="1e-06" ixz="0" iyy="0.0014" iyz="0" izz="2e-05"/>
    </inertial>
  </link>
  <joint name="joint_arm_l1" type="prismatic">
    <parent link="link_arm_l2"/>
    <child link="link_arm_l1"/>
    <origin xyz="0 0 0.013" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.13" effort="50" velocity="2"/>
  </joint>
  <link name="link_arm_l0">
    <inertial>
      <origin xyz="0 0.001 -0.12" rpy="0 0 0"/>
      <mass value="0.43"/>
      <inertia ixx="0.0013" ixy="1e-06" ixz="0" iyy="0.0013" iyz="0" izz="2e-05"/>
    </inertial>
  </link>
  <joint name="joint_arm_l0" type="prismatic">
    <parent link="link_arm_l1"/>
    <child link="link_arm_l0"/>
    <origin xyz="0 0 0.013" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.13" effort="50" velocity="2"/>
  </joint>
  <link name="link_wrist_yaw">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="2e-05" ixy="0" ixz="0" iyy="2e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <joint name="joint_wrist_yaw" type="revolute">
    <parent link="link_arm_l0"/>
    <child link="link_wrist_yaw"/>
    <origin xyz="0.083 -0.03 0" rpy="1.5708 0 -1.5708"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.75" upper="4.0" effort="50" velocity="2"/>
  </joint>
  <link name="link_wrist_pitch">
    <inertial>
      <origin xyz="0 -0.02 0.01" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="9e-05" ixy="1e-06" ixz="0" iyy="5e-05" iyz="0" izz="8e-05"/>
    </inertial>
  </link>
  <joint name="joint_wrist_pitch" type="revolute">
    <parent link="link_wrist_yaw"/>
    <child link="link_wrist_pitch"/>
    <origin xyz="0 -0.0195 -0.0575" rpy="1.5708 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.5" upper="0.5" effort="50" velocity="2"/>
  </joint>
  <link name="link_wrist_roll">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4e-05" ixy="0" ixz="0" iyy="4e-05" iyz="0" izz="3e-05"/>
    </inertial>
  </link>
  <joint name="joint_wrist_roll" type="revolute">
    <parent link="link_wrist_pitch"/>
    <child link="link_wrist_roll"/>
    <origin xyz="-0.0186 -0.0172 0.0" rpy="3.1416 1.5708 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="50" velocity="2"/>
  </joint>
  <link name="link_gripper">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.17"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor11_description/meshes/gripper.STL"/></geometry>
    </visual>
  </link>
  <joint name="joint_gripper" type="fixed">
    <parent link="link_wrist_roll"/>
    <child link="link_gripper"/>
    <origin xyz="0 0 0.02" rpy="0 0 3.1416"/>
  </joint>
  <link name="link_finger_left">
    <inertial>
      <origin xyz="0 0.01 0.03" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="5e-06" ixy="0" ixz="0" iyy="5e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <link name="link_finger_right">
    <inertial>
      <origin xyz="0 -0.01 0.03" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="5e-06" ixy="0" ixz="0" iyy="5e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="joint_finger_left" type="revolute">
    <parent link="link_gripper"/>
    <child link="link_finger_left"/>
    <origin xyz="0 0.02 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="50" velocity="2"/>
  </joint>
  <joint name="joint_finger_right" type="revolute">
    <parent link="link_gripper"/>
    <child link="link_finger_right"/>
    <origin xyz="0 -0.02 0.05" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="50" velocity="2"/>
    <mimic joint="joint_finger_left" multiplier="1" offset="0"/>
  </joint>
  <link name="fingertip_sensor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-06"/>
      <inertia ixx="2.8e-08" ixy="6.3e-08" ixz="0" iyy="2.8e-08" iyz="0" izz="3.5e-08"/>
    </inertial>
  </link>
  <joint name="fingertip_sensor_joint" type="fixed">
    <parent link="link_finger_left"/>
    <child link="fingertip_sensor"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="link_head">
    <inertial>
      <origin xyz="0.03 0.01 0.02" rpy="0 0 0"/>
      <mass value="0.13"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="joint_head" type="fixed">
    <parent link="link_mast"/>
    <child link="link_head"/>
    <origin xyz="0 1.33 0" rpy="1.5708 -1.5708 3.1416"/>
  </joint>
  <link name="link_head_pan">
    <inertial>
      <origin xyz="0.004 0.001 0.02" rpy="0 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="3e-05" ixy="0" ixz="0" iyy="3e-05" iyz="0" izz="2e-05"/>
    </inertial>
  </link>
  <joint name="joint_head_pan" type="revolute">
    <parent link="link_head"/>
    <child link="link_head_pan"/>
    <origin xyz="0.136 0.077 -0.043" rpy="0 3.1416 1.5708"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.0" upper="1.7" effort="50" velocity="2"/>
  </joint>
  <link name="link_head_tilt">
    <inertial>
      <origin xyz="0.01 0.02 0.03" rpy="0 0 0"/>
      <mass value="0.28"/>
      <inertia ixx="0.0002" ixy="1e-05" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="joint_head_tilt" type="revolute">
    <parent link="link_head_pan"/>
    <child link="link_head_tilt"/>
    <origin xyz="-0.0128 -0.0097 0.0264" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="0.8" effort="50" velocity="2"/>
  </joint>
  <link name="camera_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-06"/>
      <inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/>
    </inertial>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="link_head_tilt"/>
    <child link="camera_link"/>
    <origin xyz="0.03 -0.01 0.04" rpy="0 0 0"/>
  </joint>
  <transmission name="lift_trans"><type>transmission_interface/SimpleTransmission</type><joint name="joint_lift"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint><actuator name="lift_motor"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
  <gazebo reference="base_link"><material>Gazebo/Grey</material></gazebo>
</robot>
