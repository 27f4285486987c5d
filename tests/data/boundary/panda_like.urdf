<?xml version="1.0"?>
<!-- A Panda-like 7-DOF arm: the Franka Panda's kinematics, joint limits (joint 4 in
     [-3.07, -0.07] rad: q = 0 is outside it), efforts and velocities, approximate inertias. -->
<robot name="panda_like">
  <link name="panda_link0">
    <inertial>
      <origin xyz="-0.025 0 0.06" rpy="0 0 0"/>
      <mass value="2.9"/>
      <inertia ixx="0.012277" ixy="0" ixz="0" iyy="0.012277" iyz="0" izz="0.005220"/>
    </inertial>
  </link>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0.0039 0.0021 -0.0476" rpy="0 0 0"/>
      <mass value="4.97"/>
      <inertia ixx="0.021040" ixy="0" ixz="0" iyy="0.021040" iyz="0" izz="0.008946"/>
    </inertial>
  </link>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.0031 -0.0287 0.005" rpy="0 0 0"/>
      <mass value="0.646"/>
      <inertia ixx="0.002735" ixy="0" ixz="0" iyy="0.002735" iyz="0" izz="0.001163"/>
    </inertial>
  </link>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.0275 0.0393 -0.0665" rpy="0 0 0"/>
      <mass value="3.23"/>
      <inertia ixx="0.013674" ixy="0" ixz="0" iyy="0.013674" iyz="0" izz="0.005814"/>
    </inertial>
  </link>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.0532 0.1047 0.0275" rpy="0 0 0"/>
      <mass value="3.59"/>
      <inertia ixx="0.015198" ixy="0" ixz="0" iyy="0.015198" iyz="0" izz="0.006462"/>
    </inertial>
  </link>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-0.012 0.0411 -0.0383" rpy="0 0 0"/>
      <mass value="1.23"/>
      <inertia ixx="0.005207" ixy="0" ixz="0" iyy="0.005207" iyz="0" izz="0.002214"/>
    </inertial>
  </link>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.0601 -0.0141 -0.0105" rpy="0 0 0"/>
      <mass value="1.67"/>
      <inertia ixx="0.007070" ixy="0" ixz="0" iyy="0.007070" iyz="0" izz="0.003006"/>
    </inertial>
  </link>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0.0105 -0.0043 0.0617" rpy="0 0 0"/>
      <mass value="0.735"/>
      <inertia ixx="0.003112" ixy="0" ixz="0" iyy="0.003112" iyz="0" izz="0.001323"/>
    </inertial>
  </link>
  <link name="panda_link8"/>
  <joint name="panda_joint1" type="revolute">
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <origin xyz="0 -0.316 0" rpy="1.5707963267949 0 0"/>
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <origin xyz="0.0825 0 0" rpy="1.5707963267949 0 0"/>
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267949 0 0"/>
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <origin xyz="0.088 0 0" rpy="1.5707963267949 0 0"/>
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
  </joint>
</robot>
