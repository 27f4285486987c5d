<?xml version="1.0"?>
<!-- drake_manip prismatic_1dof: a mass on a horizontal prismatic joint along world x
     (CS223A ch. 7, Fig 7.9 and 7.14). Defaults: m = 1 kg, no damping. A spring
     (stiffness, spring_reference) and Coulomb friction are added by drake_manip.models,
     not by this file. Gravity (-z) is perpendicular to the joint and does no work. -->
<robot name="prismatic_1dof">
  <material name="rail"><color rgba="0.6 0.6 0.6 1"/></material>
  <material name="body"><color rgba="0.2 0.4 0.8 1"/></material>

  <link name="world"/>
  <link name="base">
    <visual name="rail">
      <origin xyz="0 0 -0.075" rpy="0 0 0"/>
      <geometry><box size="4 0.1 0.05"/></geometry>
      <material name="rail"/>
    </visual>
  </link>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- The moving mass: a point mass at the body origin (rotational inertia is irrelevant
       on a prismatic joint). -->
  <link name="mass">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual name="block">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
      <material name="body"/>
    </visual>
  </link>
  <joint name="x" type="prismatic">
    <parent link="base"/>
    <child link="mass"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1000"/>
    <dynamics damping="0.0"/>
  </joint>
  <frame name="end_effector" link="mass" xyz="0 0 0" rpy="0 0 0"/>

  <transmission type="SimpleTransmission" name="x_transmission">
    <actuator name="x_actuator"/>
    <joint name="x"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
