<?xml version="1.0"?>
<!-- The package folder of the vendor-style files beside it. It declares itself other_name while
     the URDFs name their meshes package://vendor_description/...: a package renamed without its
     files being updated. Test data for drake_manip.robots.user_robot. -->
<package format="2">
  <name>other_name</name>
  <version>0.1.0</version>
  <description>Vendor-style arms whose mesh URIs name a package this package.xml does not declare.</description>
  <maintainer email="nobody@example.com">drake_manip tests</maintainer>
  <license>BSD</license>
</package>
