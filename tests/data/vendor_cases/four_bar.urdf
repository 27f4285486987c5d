<?xml version="1.0" ?>
<!-- A planar parallelogram four-bar linkage (links 1 m long, pivots 1 m apart on the base) whose
     loop is closed by a drake:ball_constraint between the coupler's end and the rocker's end, as
     closed-chain descriptions for Drake are written. Joint axes along z, perpendicular to gravity.
     Test data for drake_manip.robots.user_robot. -->
<robot name="four_bar" xmlns:drake="http://drake.mit.edu">
  <link name="base"/>
  <link name="crank">
    <inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.001" iyy="0.08" izz="0.08" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="coupler">
    <inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.001" iyy="0.08" izz="0.08" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="rocker">
    <inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.001" iyy="0.08" izz="0.08" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="crank_joint" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/>
    <parent link="base"/>
    <child link="crank"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <joint name="coupler_joint" type="revolute">
    <origin xyz="1 0 0" rpy="0 0 -1.5707963267948966"/>
    <parent link="crank"/>
    <child link="coupler"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <joint name="rocker_joint" type="revolute">
    <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/>
    <parent link="base"/>
    <child link="rocker"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
  <drake:ball_constraint>
    <drake:ball_constraint_body_A name="coupler"/>
    <drake:ball_constraint_body_B name="rocker"/>
    <drake:ball_constraint_p_AP value="1 0 0"/>
    <drake:ball_constraint_p_BQ value="1 0 0"/>
  </drake:ball_constraint>
</robot>
