<?xml version="1.0" ?>
<!-- A two-joint arm with what Drake's parser warns about: a massless link given a rotational
     inertia. Used, with its meshes left out of the load and this header comment, to check that
     Drake's messages cite this file and its lines. Test data for drake_manip.robots.user_robot. -->
<robot name="drake_messages_arm">
  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://not_installed/meshes/base.stl"/></geometry>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="upper"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <parent link="upper"/>
    <child link="massless_sensor"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <link name="massless_sensor">
    <inertial>
      <mass value="0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
</robot>
