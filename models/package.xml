<?xml version="1.0"?>
<!-- The drake_manip robot models: register with Parser.package_map().AddPackageXml(). -->
<package format="2">
  <name>drake_manip</name>
  <version>0.1.0</version>
  <description>
    Robot models of CS223A chapter 7 (Manipulator Control) for Drake: a 1-DOF prismatic
    mass, a planar two-link RR arm with point masses, a planar RP arm, a flexible joint
    (motor rotor and link coupled by a torsional spring), and a 7-DOF arm in the style of the
    KUKA LBR iiwa 14 (iiwa14). No meshes: primitive visuals only.
  </description>
  <maintainer email="drake_manip@example.com">drake_manip developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
