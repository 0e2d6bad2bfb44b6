<?xml version="1.0"?>
<!-- A URDF with one xacro expression left in a number: ${pi/2} in an rpy. -->
<robot name="x">
  <link name="base"/><link name="l1"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 ${pi/2} 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
