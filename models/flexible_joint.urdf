<?xml version="1.0"?>
<!-- drake_manip flexible_joint: a motor rotor (inertia I_m = 0.05 kg m^2, joint `motor`,
     actuated) driving a link (inertia I_L = 0.2 kg m^2) through a torsional spring: the
     passive joint `deflection` (rotor to link, coaxial) whose spring, k = 16 N m/rad,
     is added by drake_manip.models as a RevoluteSpring (URDF has no springs); the
     joint's damping (0.02 N m s/rad) is the structural damping.
     Deliberately under-actuated: 1 actuator, 2 velocities. The spring is the unmodelled
     structural mode of CS223A ch. 7, section 7.4.1; free two-inertia resonance
     sqrt(k (I_m + I_L) / (I_m I_L)) = 20 rad/s with these defaults.
     q = [motor angle, deflection]; link angle = q[0] + q[1].
     Both axes are world z and both centres of mass lie on the axis, so gravity does
     no work (balanced rotor and link). -->
<robot name="flexible_joint">
  <material name="base"><color rgba="0.3 0.3 0.3 1"/></material>
  <material name="rotor"><color rgba="0.2 0.5 0.8 1"/></material>
  <material name="link"><color rgba="0.9 0.6 0.1 1"/></material>
  <material name="tip"><color rgba="0.8 0.1 0.1 1"/></material>

  <link name="world"/>
  <link name="base">
    <visual name="motor_housing">
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.1"/></geometry>
      <material name="base"/>
    </visual>
  </link>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Rotor: a disk about z, I_m = izz, ixx = iyy = izz / 2. -->
  <link name="rotor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.025" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.05"/>
    </inertial>
    <visual name="rotor_disk">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.04"/></geometry>
      <material name="rotor"/>
    </visual>
    <visual name="rotor_marker">
      <origin xyz="0.09 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.01"/></geometry>
      <material name="tip"/>
    </visual>
  </link>
  <joint name="motor" type="continuous">
    <parent link="base"/>
    <child link="rotor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1000"/>
    <dynamics damping="0.0"/>
  </joint>

  <!-- Link: a balanced bar about z, I_L = izz, ixx = iyy = izz / 2. -->
  <link name="link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.2"/>
    </inertial>
    <visual name="link_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.8 0.04 0.04"/></geometry>
      <material name="link"/>
    </visual>
    <visual name="link_tip">
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="tip"/>
    </visual>
  </link>
  <joint name="deflection" type="continuous">
    <parent link="rotor"/>
    <child link="link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.02"/>
  </joint>
  <frame name="end_effector" link="link" xyz="0.4 0 0" rpy="0 0 0"/>

  <!-- Only the motor is actuated. -->
  <transmission type="SimpleTransmission" name="motor_transmission">
    <actuator name="motor_actuator"/>
    <joint name="motor"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
