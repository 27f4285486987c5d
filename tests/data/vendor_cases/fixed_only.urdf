<?xml version="1.0" ?>
<!-- A robot description with no movable joint: a base and a tool bolted together (a fixture
     shipped in a vendor's package). Test data for drake_manip.robots.user_robot. -->
<robot name="fixture">
  <link name="base_link">
    <inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tool">
    <inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="tool"/>
  </joint>
</robot>
