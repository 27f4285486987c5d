<?xml version="1.0"?>
<!-- A 7-DOF arm with a light, heavily damped wrist joint: drake_manip's iiwa14 model
     (models/iiwa14.urdf, the kinematics and inertias of Drake's KUKA LBR iiwa 14 description)
     with joint 7's viscous damping raised from 0.5 to 2.0 N m s/rad. Joint 7 carries only
     link 7 (1.2 kg, izz = 0.001 kg m^2 about its axis, centre of mass on the axis), so at a
     1 kHz step h D = 0.002 kg m^2 is twice the joint's own inertia: a discrete plant that applies
     the damping implicitly, (M + h D) a = tau - c(q, v) - D v, then answers a continuous
     model's torque with a third of the commanded wrist acceleration.
     Units: m, kg, kg m^2, rad, N m, rad/s, N m s/rad. -->
<robot xmlns:drake="http://drake.mit.edu" name="damped_wrist_arm">
  <material name="grey"><color rgba="0.4 0.4 0.4 1"/></material>
  <material name="orange"><color rgba="1.0 0.4235 0.0392 1"/></material>
  <material name="silver"><color rgba="0.6 0.6 0.6 1"/></material>

  <link name="world"/>
  <joint name="iiwa_base_joint" type="fixed">
    <parent link="world"/>
    <child link="iiwa_link_0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="iiwa_link_0">
    <inertial>
      <origin xyz="-0.1 0 0.07" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.03"/>
    </inertial>
    <visual name="link_0_base">
      <origin xyz="0 0 0.07875" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.1575"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="320" velocity="1.4835298641951802"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="iiwa_link_1">
    <inertial>
      <origin xyz="0 -0.03 0.12" rpy="0 0 0"/>
      <mass value="5.76"/>
      <inertia ixx="0.033" ixy="0" ixz="0" iyy="0.0333" iyz="0" izz="0.0123"/>
    </inertial>
    <visual name="link_1_body">
      <origin xyz="0 0 0.10125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.2025"/></geometry>
      <material name="grey"/>
    </visual>
    <visual name="link_1_joint">
      <origin xyz="0 0 0.2025" rpy="0 0 0"/>
      <geometry><sphere radius="0.085"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin xyz="0 0 0.2025" rpy="1.570796326794897 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="320" velocity="1.4835298641951802"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="iiwa_link_2">
    <inertial>
      <origin xyz="0.0003 0.059 0.042" rpy="0 0 0"/>
      <mass value="6.35"/>
      <inertia ixx="0.0305" ixy="0" ixz="0" iyy="0.0304" iyz="0" izz="0.011"/>
    </inertial>
    <visual name="link_2_body">
      <origin xyz="0 0.10225 0" rpy="1.570796326794897 0 0"/>
      <geometry><cylinder radius="0.07" length="0.2045"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin xyz="0 0.2045 0" rpy="1.570796326794897 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="176" velocity="1.7453292519943295"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="iiwa_link_3">
    <inertial>
      <origin xyz="0 0.03 0.13" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.025" ixy="0" ixz="0" iyy="0.0238" iyz="0" izz="0.0076"/>
    </inertial>
    <visual name="link_3_body">
      <origin xyz="0 0 0.10775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2155"/></geometry>
      <material name="grey"/>
    </visual>
    <visual name="link_3_joint">
      <origin xyz="0 0 0.2155" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
      <material name="silver"/>
    </visual>
  </link>

  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin xyz="0 0 0.2155" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="176" velocity="1.3089969389957472"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="iiwa_link_4">
    <inertial>
      <origin xyz="0 0.067 0.034" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.017" ixy="0" ixz="0" iyy="0.0164" iyz="0" izz="0.006"/>
    </inertial>
    <visual name="link_4_body">
      <origin xyz="0 0.09225 0" rpy="1.570796326794897 0 0"/>
      <geometry><cylinder radius="0.065" length="0.1845"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin xyz="0 0.1845 0" rpy="-1.570796326794897 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="110" velocity="2.2689280275926285"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="iiwa_link_5">
    <inertial>
      <origin xyz="0.0001 0.021 0.076" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.0087" iyz="0" izz="0.00449"/>
    </inertial>
    <visual name="link_5_body">
      <origin xyz="0 0 0.10775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2155"/></geometry>
      <material name="grey"/>
    </visual>
    <visual name="link_5_joint">
      <origin xyz="0 0 0.2155" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="silver"/>
    </visual>
  </link>

  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin xyz="0 0 0.2155" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="40" velocity="2.356194490192345"/>
    <dynamics damping="0.5"/>
  </joint>
  <link name="iiwa_link_6">
    <inertial>
      <origin xyz="0 0.0006 0.0004" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0049" ixy="0" ixz="0" iyy="0.0047" iyz="0" izz="0.0036"/>
    </inertial>
    <visual name="link_6_body">
      <origin xyz="0 0.0405 0" rpy="1.570796326794897 0 0"/>
      <geometry><cylinder radius="0.055" length="0.081"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin xyz="0 0.081 0" rpy="-1.570796326794897 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05432619099" upper="3.05432619099" effort="40" velocity="2.356194490192345"/>
    <dynamics damping="2.0"/>
  </joint>
  <link name="iiwa_link_7">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <visual name="link_7_flange">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.045"/></geometry>
      <material name="grey"/>
    </visual>
    <visual name="link_7_marker">
      <origin xyz="0.03 0 0.045" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.01"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
  <!-- The end effector: the centre of the flange, axes parallel to iiwa_link_7's. -->
  <frame name="end_effector" link="iiwa_link_7" xyz="0 0 0.045" rpy="0 0 0"/>

  <transmission type="SimpleTransmission" name="iiwa_joint_1_transmission">
    <actuator name="iiwa_joint_1_actuator"/>
    <joint name="iiwa_joint_1"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="iiwa_joint_2_transmission">
    <actuator name="iiwa_joint_2_actuator"/>
    <joint name="iiwa_joint_2"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="iiwa_joint_3_transmission">
    <actuator name="iiwa_joint_3_actuator"/>
    <joint name="iiwa_joint_3"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="iiwa_joint_4_transmission">
    <actuator name="iiwa_joint_4_actuator"/>
    <joint name="iiwa_joint_4"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="iiwa_joint_5_transmission">
    <actuator name="iiwa_joint_5_actuator"/>
    <joint name="iiwa_joint_5"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="iiwa_joint_6_transmission">
    <actuator name="iiwa_joint_6_actuator"/>
    <joint name="iiwa_joint_6"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="iiwa_joint_7_transmission">
    <actuator name="iiwa_joint_7_actuator"/>
    <joint name="iiwa_joint_7"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
