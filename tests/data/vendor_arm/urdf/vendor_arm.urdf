<?xml version="1.0" ?>
<!-- A 6-DOF arm written the way robot vendors ship their ROS descriptions: no <transmission>
     elements (so Drake would create no actuators), a free root link, <gazebo> extensions,
     COLLADA visuals and STL collision meshes in a ROS package (ur_description) that is not
     installed, and one local STL mesh. Kinematics and link masses are modelled on the UR5's
     published Denavit-Hartenberg table (d1 = 0.089159, a2 = -0.425, a3 = -0.39225,
     d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m; masses 3.7, 8.393, 2.275, 1.219, 1.219,
     0.1879 kg). Link frames are the DH frames before each joint's rotation, so a joint's origin
     is the previous row's fixed part Tz(d) Tx(a) Rx(alpha). Test data for
     drake_manip.user_robot. -->
<robot name="vendor_arm">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.00443" ixy="0" ixz="0" iyy="0.00443" iyz="0" izz="0.0072"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://ur_description/meshes/ur5/visual/base.dae"/></geometry>
    </visual>
    <visual name="base_local">
      <geometry><mesh filename="../meshes/base.stl"/></geometry>
    </visual>
    <collision name="base_local">
      <geometry><mesh filename="../meshes/base.stl"/></geometry>
    </collision>
    <collision name="base_cylinder">
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.06"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.15"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 0.063549" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.0103" ixy="0" ixz="0" iyy="0.0103" iyz="0" izz="0.0067"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://ur_description/meshes/ur5/visual/shoulder.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur_description/meshes/ur5/collision/shoulder.stl"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.15"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.0151" ixy="0" ixz="0" iyy="0.1338" iyz="0" izz="0.1338"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://ur_description/meshes/ur5/visual/upperarm.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur_description/meshes/ur5/collision/upperarm.stl"/></geometry>
    </collision>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150.0" velocity="3.15"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.24225 0 0.0265" rpy="0 0 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.0041" ixy="0" ixz="0" iyy="0.0312" iyz="0" izz="0.0312"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://ur_description/meshes/ur5/visual/forearm.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur_description/meshes/ur5/collision/forearm.stl"/></geometry>
    </collision>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.2"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.10735" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0025" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0022"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://ur_description/meshes/ur5/visual/wrist1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur_description/meshes/ur5/collision/wrist1.stl"/></geometry>
    </collision>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.2"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.09285" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0025" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0022"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://ur_description/meshes/ur5/visual/wrist2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur_description/meshes/ur5/collision/wrist2.stl"/></geometry>
    </collision>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.2"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.081141" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00013"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://ur_description/meshes/ur5/visual/wrist3.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur_description/meshes/ur5/collision/wrist3.stl"/></geometry>
    </collision>
  </link>

  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>

  <gazebo reference="shoulder_link">
    <selfCollide>true</selfCollide>
  </gazebo>
  <gazebo>
    <plugin name="ros_control" filename="libgazebo_ros_control.so">
      <robotNamespace>/</robotNamespace>
    </plugin>
  </gazebo>
</robot>
