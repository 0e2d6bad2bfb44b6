<?xml version="1.0"?>
<!-- A xacro file saved as .urdf: an include, without the xacro namespace declared. -->
<robot name="x">
  <xacro:include filename="$(find my_description)/urdf/arm.xacro"/>
  <link name="base"/><link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
