<?xml version="1.0" ?>
<!-- A 3-DOF arm written the way Kinova's descriptions are: a material "carbon_fibre" defined at the
     top of the file and defined again, in another colour, inside a link's visual (Drake refuses the
     second definition, but only when the visual is loaded: when its mesh resolves). Meshes named
     package://vendor_description/ inside a package folder whose package.xml declares other_name.
     Test data for drake_manip.robots.user_robot. -->
<robot name="duplicate_material_arm">
  <material name="carbon_fibre">
    <color rgba="0.792 0.820 0.933 1.0"/>
  </material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.7"/>
      <inertia ixx="0.0046" ixy="0" ixz="0" iyy="0.0046" iyz="0" izz="0.0028"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/link.obj"/></geometry>
      <material name="carbon_fibre"/>
    </visual>
  </link>

  <joint name="joint_1" type="continuous">
    <origin xyz="0 0 0.156" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.39"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.01 -0.07" rpy="0 0 0"/>
      <mass value="1.38"/>
      <inertia ixx="0.0046" ixy="0" ixz="0" iyy="0.0045" iyz="0" izz="0.0014"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/link.obj"/></geometry>
      <material name="carbon_fibre">
        <color rgba="0.1 0.1 0.1 1.0"/>
      </material>
    </visual>
  </link>

  <joint name="joint_2" type="revolute">
    <origin xyz="0 0.005 -0.128" rpy="1.5707963267948966 0 0"/>
    <parent link="shoulder_link"/>
    <child link="arm_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.41" upper="2.41" effort="39" velocity="1.39"/>
  </joint>
  <link name="arm_link">
    <inertial>
      <origin xyz="0 -0.21 -0.01" rpy="0 0 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.036" ixy="0" ixz="0" iyy="0.0023" iyz="0" izz="0.035"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/link.obj"/></geometry>
      <material name="carbon_fibre"/>
    </visual>
  </link>

  <joint name="joint_3" type="revolute">
    <origin xyz="0 -0.41 0" rpy="3.141592653589793 0 0"/>
    <parent link="arm_link"/>
    <child link="forearm_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.66" upper="2.66" effort="39" velocity="1.39"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="0 0.2 -0.01" rpy="0 0 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.011" ixy="0" ixz="0" iyy="0.0007" iyz="0" izz="0.011"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://vendor_description/meshes/link.obj"/></geometry>
      <material name="carbon_fibre"/>
    </visual>
  </link>
  <link name="tool_frame"/>
  <joint name="tool_joint" type="fixed">
    <origin xyz="0 0.3 0" rpy="0 0 0"/>
    <parent link="forearm_link"/>
    <child link="tool_frame"/>
  </joint>
</robot>
