<?xml version="1.0"?>
<!-- A 7-DoF spatial arm (Franka/KUKA-like kinematics, invented inertias) on a differential base.
     It exercises: a fixed root above the base (base_footprint, lumped into base_link through the
     inverse transform), fixed joints lumped into the base (caster, arm mount) and into link7
     (flange, hand), full inertia tensors with off-diagonal terms, rpy-rotated joint origins,
     axes alternating between +z and -z, wheels spinning about their own z turned by rpy onto
     the base's +y, and the usual extras (materials, meshes, transmissions, gazebo tags,
     dynamics, safety controllers), which the loader ignores. -->
<robot name="arm7">
  <material name="arm_white"><color rgba="0.9 0.9 0.9 1"/></material>
  <material name="dark"><color rgba="0.2 0.2 0.2 1"/></material>
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.05 0 0.06" rpy="0 0 0"/>
      <mass value="25.0"/>
      <inertia ixx="0.55026" ixy="0" ixz="0.0129965" iyy="0.9" iyz="0" izz="1.19974"/>
    </inertial>
    <visual>
      <geometry><box size="0.6 0.45 0.2"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <geometry><box size="0.6 0.45 0.2"/></geometry>
    </collision>
  </link>
  <link name="wheel_r">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0031" ixy="0" ixz="0" iyy="0.0031" iyz="0" izz="0.0049"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.09" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.09" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="wheel_r_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_r"/>
    <origin xyz="0 -0.24 0.01" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="8" velocity="20"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="wheel_l">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0031" ixy="0" ixz="0" iyy="0.0031" iyz="0" izz="0.0049"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.09" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.09" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="wheel_l_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_l"/>
    <origin xyz="0 0.24 0.01" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="8" velocity="20"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="caster">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster"/>
    <origin xyz="0.25 0 -0.06" rpy="0 0 0"/>
  </joint>
  <link name="arm_mount">
    <inertial>
      <origin xyz="-0.025 0 0.03" rpy="0 0 0"/>
      <mass value="2.9"/>
      <inertia ixx="0.01101" ixy="-9.93347e-05" ixz="0" iyy="0.01199" iyz="0" izz="0.015"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://arm7_description/meshes/link0.dae" scale="1 1 1"/></geometry>
      <material name="arm_white"/>
    </visual>
  </link>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="arm_mount"/>
    <origin xyz="0.12 0 0.1" rpy="0 0 0.05"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 -0.035 -0.07" rpy="0 0 0"/>
      <mass value="3.9"/>
      <inertia ixx="0.0708514" ixy="0.000592642" ixz="-0.00296986" iyy="0.0675963" iyz="0.011843" izz="0.0116523"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://arm7_description/meshes/link1.dae" scale="1 1 1"/></geometry>
      <material name="arm_white"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="arm_mount"/>
    <child link="link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="87" velocity="2.1"/>
    <safety_controller k_position="100" k_velocity="40" soft_lower_limit="-2.75" soft_upper_limit="2.75"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 -0.07 0.032" rpy="0 0 0"/>
      <mass value="3.6"/>
      <inertia ixx="0.0295488" ixy="0.00298574" ixz="0.000287981" iyy="0.0102446" iyz="-0.00190545" izz="0.0288066"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://arm7_description/meshes/link2.dae" scale="1 1 1"/></geometry>
      <material name="arm_white"/>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7" upper="1.7" effort="87" velocity="2.1"/>
    <safety_controller k_position="100" k_velocity="40" soft_lower_limit="-1.65" soft_upper_limit="1.65"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.044 0.025 -0.038" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.0143788" ixy="-0.000162663" ixz="-0.00205065" iyy="0.0159837" iyz="-0.000205751" izz="0.00833753"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://arm7_description/meshes/link3.dae" scale="1 1 1"/></geometry>
      <material name="arm_white"/>
    </visual>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="87" velocity="2.1"/>
    <safety_controller k_position="100" k_velocity="40" soft_lower_limit="-2.75" soft_upper_limit="2.75"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="-0.038 0.039 0.025" rpy="0 0 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.0140238" ixy="-0.000117243" ixz="-0.000309553" iyy="0.0145784" iyz="0.00152707" izz="0.00889786"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://arm7_description/meshes/link4.dae" scale="1 1 1"/></geometry>
      <material name="arm_white"/>
    </visual>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.07" upper="3.0" effort="87" velocity="2.1"/>
    <safety_controller k_position="100" k_velocity="40" soft_lower_limit="0.12" soft_upper_limit="2.95"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0.038 -0.11" rpy="0 0 0"/>
      <mass value="1.9"/>
      <inertia ixx="0.0341733" ixy="0.00171828" ixz="-0.00281083" iyy="0.0295119" iyz="0.00019629" izz="0.00881481"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://arm7_description/meshes/link5.dae" scale="1 1 1"/></geometry>
      <material name="arm_white"/>
    </visual>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="12" velocity="2.6"/>
    <safety_controller k_position="100" k_velocity="40" soft_lower_limit="-2.75" soft_upper_limit="2.75"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.051 0.0065 0.0087" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00204617" ixy="-0.000261499" ixz="0.000588702" iyy="0.00423096" iyz="-0.000135591" izz="0.00472287"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://arm7_description/meshes/link6.dae" scale="1 1 1"/></geometry>
      <material name="arm_white"/>
    </visual>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.7" upper="0.02" effort="12" velocity="2.6"/>
    <safety_controller k_position="100" k_velocity="40" soft_lower_limit="-3.65" soft_upper_limit="-0.03"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.0105 0.0043 0.061" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0120051" ixy="0.000300011" ixz="-0.00187701" iyy="0.00990635" iyz="0.000665804" izz="0.00528854"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://arm7_description/meshes/link7.dae" scale="1 1 1"/></geometry>
      <material name="arm_white"/>
    </visual>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="12" velocity="2.6"/>
    <safety_controller k_position="100" k_velocity="40" soft_lower_limit="-2.75" soft_upper_limit="2.75"/>
  </joint>
  <link name="flange">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00015"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link7"/>
    <child link="flange"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0 0.002 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.00232534" ixy="0.000564642" ixz="0" iyy="0.000674664" iyz="0" izz="0.0023"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://arm7_description/meshes/hand.dae" scale="1 1 1"/></geometry>
      <material name="arm_white"/>
    </visual>
  </link>
  <joint name="hand_joint" type="fixed">
    <parent link="flange"/>
    <child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <transmission name="joint1_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint1_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <transmission name="joint2_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint2"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint2_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <transmission name="joint3_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint3"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint3_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <transmission name="joint4_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint4"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint4_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <transmission name="joint5_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint5"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint5_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <transmission name="joint6_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint6"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint6_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <transmission name="joint7_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint7"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint7_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="base_link"><material>Gazebo/DarkGrey</material></gazebo>
  <gazebo>
    <plugin name="diff_drive" filename="libgazebo_ros_diff_drive.so">
      <leftJoint>wheel_l_joint</leftJoint><rightJoint>wheel_r_joint</rightJoint>
      <wheelSeparation>0.48</wheelSeparation><wheelDiameter>0.18</wheelDiameter>
    </plugin>
  </gazebo>
</robot>
