<?xml version="1.0"?>
<!-- drake_manip two_link_arm: the planar RR arm of CS223A ch. 7, Fig 7.16.
     Point masses m1 = 2 kg at the end of link 1 and m2 = 1 kg at the end of link 2,
     l1 = l2 = 1 m, no rotational inertia about the masses, parallel joint axes.
     The arm is built in its own x-y plane with the joint axes along +z of `base`;
     `world_to_base` places that plane in the world. Default plane "vertical":
     rpy = (pi/2, 0, 0) maps base z to world -y, so the arm moves in the world x-z plane,
     gravity (-z) acts in that plane, q = 0 points the arm along +x (horizontal), and a
     positive q raises it (counter-clockwise seen with x right and z up).
     Plane "horizontal": rpy = (0, 0, 0), the arm moves in the world x-y plane. -->
<robot name="two_link_arm">
  <material name="base"><color rgba="0.3 0.3 0.3 1"/></material>
  <material name="link"><color rgba="0.9 0.6 0.1 1"/></material>
  <material name="mass"><color rgba="0.8 0.1 0.1 1"/></material>

  <link name="world"/>
  <link name="base">
    <visual name="base_hub">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
      <material name="base"/>
    </visual>
  </link>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="1.0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual name="link1_rod">
      <origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="1.0"/></geometry>
      <material name="link"/>
    </visual>
    <visual name="link1_mass">
      <origin xyz="1.0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="mass"/>
    </visual>
  </link>
  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1000"/>
    <dynamics damping="0.0"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="1.0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual name="link2_rod">
      <origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="1.0"/></geometry>
      <material name="link"/>
    </visual>
    <visual name="link2_mass">
      <origin xyz="1.0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="mass"/>
    </visual>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1000"/>
    <dynamics damping="0.0"/>
  </joint>
  <!-- The end effector: at the point mass m2, axes parallel to link2's. -->
  <frame name="end_effector" link="link2" xyz="1.0 0 0" rpy="0 0 0"/>

  <transmission type="SimpleTransmission" name="joint1_transmission">
    <actuator name="joint1_actuator"/>
    <joint name="joint1"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="joint2_transmission">
    <actuator name="joint2_actuator"/>
    <joint name="joint2"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
