<?xml version="1.0"?>
<!-- drake_manip rp_arm: a planar RP arm. Joint 1 revolute (q1, rad); joint 2 prismatic
     along link 1 (q2 = d2, m), limited to [0.5, 1.0] m.
     Link 1: m1 = 1.0 kg, centre of mass at L1 = 0.2 m from joint 1 along the link,
     Izz1 = 0.1 kg m^2 about its centre of mass (axis parallel to joint 1).
     Link 2: m2 = 0.8 kg, Izz2 = 0.07 kg m^2 about its centre of mass, which sits at the
     link2 frame origin, i.e. at distance d2 from joint 1 along the link (joint 2's origin
     coincides with joint 1). The end effector frame is at the same point.
     Plane convention as two_link_arm: built in base's x-y plane, axes along base z;
     `world_to_base` rpy = (pi/2, 0, 0) is the default "vertical" plane (world x-z,
     positive q1 raises the arm), rpy = (0, 0, 0) the "horizontal" one. -->
<robot name="rp_arm">
  <material name="base"><color rgba="0.3 0.3 0.3 1"/></material>
  <material name="sleeve"><color rgba="0.2 0.5 0.8 1"/></material>
  <material name="rod"><color rgba="0.9 0.6 0.1 1"/></material>
  <material name="tip"><color rgba="0.8 0.1 0.1 1"/></material>

  <link name="world"/>
  <link name="base">
    <visual name="base_hub">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="base"/>
    </visual>
  </link>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>

  <!-- Link 1 (the sleeve). Thin along x: ixx = 0, iyy = izz (a valid rotational inertia). -->
  <link name="link1">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
    <visual name="link1_sleeve">
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.08 0.08"/></geometry>
      <material name="sleeve"/>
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

  <!-- Link 2 (the sliding rod), centre of mass at its frame origin. A uniform 1 m rod
       centred there (drawn) has m2 l^2 / 12 = 0.067, close to Izz2. -->
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.07" iyz="0" izz="0.07"/>
    </inertial>
    <visual name="link2_rod">
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="1.0"/></geometry>
      <material name="rod"/>
    </visual>
    <visual name="link2_com">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="tip"/>
    </visual>
  </link>
  <joint name="joint2" type="prismatic">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.5" upper="1.0" effort="1000"/>
    <dynamics damping="0.0"/>
  </joint>
  <frame name="end_effector" link="link2" xyz="0 0 0" rpy="0 0 0"/>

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
